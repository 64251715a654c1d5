//! Little-endian writing and checked reading of the serialized FMU-state format.

/// Appends fields to a serialized state: numbers little-endian, `f64` as its
/// IEEE-754 bits, `bool` as one byte 0 or 1.
#[derive(Debug, Default)]
pub struct Writer(pub Vec<u8>);

impl Writer {
    pub fn bytes(&mut self, b: &[u8]) {
        self.0.extend_from_slice(b);
    }
    pub fn u32(&mut self, x: u32) {
        self.bytes(&x.to_le_bytes());
    }
    pub fn i32(&mut self, x: i32) {
        self.bytes(&x.to_le_bytes());
    }
    pub fn u64(&mut self, x: u64) {
        self.bytes(&x.to_le_bytes());
    }
    pub fn f64(&mut self, x: f64) {
        self.bytes(&x.to_le_bytes());
    }
    pub fn bool(&mut self, x: bool) {
        self.bytes(&[u8::from(x)]);
    }
    /// The parameters `names` in order, each `get(name)` (`None` is a programming
    /// error: every name must be a parameter of the model).
    pub fn named_f64s(&mut self, names: &[&str], get: impl Fn(&str) -> Option<f64>) {
        for name in names {
            self.f64(get(name).unwrap_or_else(|| panic!("{name} is not a parameter")));
        }
    }
}

/// Reads the fields of a serialized state in order; every read past the end, and a
/// boolean byte other than 0 or 1, is an error with a message, never a panic.
#[derive(Debug)]
pub struct Reader<'a> {
    pub(crate) bytes: &'a [u8],
    pub(crate) pos: usize,
}

impl<'a> Reader<'a> {
    /// A reader at the start of `bytes`.
    pub fn new(bytes: &'a [u8]) -> Reader<'a> {
        Reader { bytes, pos: 0 }
    }
    pub fn take<const N: usize>(&mut self) -> Result<[u8; N], String> {
        let mut out = [0; N];
        out.copy_from_slice(self.slice(N)?);
        Ok(out)
    }
    pub fn slice(&mut self, n: usize) -> Result<&'a [u8], String> {
        let chunk = self
            .pos
            .checked_add(n)
            .and_then(|end| self.bytes.get(self.pos..end))
            .ok_or_else(|| format!("truncated: {} bytes end inside a field", self.bytes.len()))?;
        self.pos += n;
        Ok(chunk)
    }
    pub fn u32(&mut self) -> Result<u32, String> {
        self.take().map(u32::from_le_bytes)
    }
    pub fn i32(&mut self) -> Result<i32, String> {
        self.take().map(i32::from_le_bytes)
    }
    pub fn u64(&mut self) -> Result<u64, String> {
        self.take().map(u64::from_le_bytes)
    }
    pub fn f64(&mut self) -> Result<f64, String> {
        self.take().map(f64::from_le_bytes)
    }
    pub fn bool(&mut self) -> Result<bool, String> {
        match self.take::<1>()? {
            [0] => Ok(false),
            [1] => Ok(true),
            [b] => Err(format!("byte {} is {b}, not a boolean", self.pos - 1)),
        }
    }
    /// The parameters `names` in order (as [`Writer::named_f64s`] wrote them), each
    /// handed to `set(name, value)`, which refuses a value it does not take.
    pub fn named_f64s(
        &mut self,
        names: &[&str],
        mut set: impl FnMut(&str, f64) -> bool,
    ) -> Result<(), String> {
        for name in names {
            let x = self.f64()?;
            if !set(name, x) {
                return Err(format!("{name} = {x} is not a value of this parameter"));
            }
        }
        Ok(())
    }
}
