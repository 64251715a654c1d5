//! A small streaming CSV writer.
//!
//! Rows go straight through a [`BufWriter`] to the underlying writer, so memory stays
//! bounded however many rows are written. Format (RFC 4180):
//! - comma separator, `\n` line ends, one header line;
//! - numbers with Rust's shortest round-trip formatting (`{}`), so a value read back
//!   with `str::parse::<f64>` is bit-identical; non-finite values are written as
//!   `NaN`, `inf`, `-inf`, which `parse` also reads back;
//! - text fields are quoted (with `"` doubled) only when they contain a comma, a
//!   quote or a line break.
//!
//! Every row must have as many fields as the header. Call [`CsvWriter::flush`] to
//! make rows visible to readers while the run goes on, and [`CsvWriter::finish`] at
//! the end (dropping the writer also flushes, but silently ignores errors).

use std::fs::File;
use std::io::{self, BufWriter, Write};
use std::path::Path;

/// One CSV field.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Field<'a> {
    /// A floating-point number.
    Num(f64),
    /// An integer.
    Int(i64),
    /// Text, quoted when needed.
    Text(&'a str),
}

impl From<f64> for Field<'_> {
    fn from(v: f64) -> Self {
        Field::Num(v)
    }
}

impl From<i64> for Field<'_> {
    fn from(v: i64) -> Self {
        Field::Int(v)
    }
}

impl From<usize> for Field<'_> {
    fn from(v: usize) -> Self {
        Field::Int(v as i64)
    }
}

impl<'a> From<&'a str> for Field<'a> {
    fn from(v: &'a str) -> Self {
        Field::Text(v)
    }
}

impl<'a> From<&'a String> for Field<'a> {
    fn from(v: &'a String) -> Self {
        Field::Text(v)
    }
}

/// Streaming CSV writer with a fixed number of columns.
pub struct CsvWriter<W: Write> {
    out: BufWriter<W>,
    columns: usize,
    rows: u64,
}

impl CsvWriter<File> {
    /// Creates (truncates) the file at `path` and writes the header.
    pub fn create<P: AsRef<Path>>(path: P, header: &[&str]) -> io::Result<Self> {
        CsvWriter::new(File::create(path)?, header)
    }
}

impl<W: Write> CsvWriter<W> {
    /// Wraps `writer` and writes the header line.
    pub fn new(writer: W, header: &[&str]) -> io::Result<Self> {
        if header.is_empty() {
            return Err(io::Error::new(
                io::ErrorKind::InvalidInput,
                "empty CSV header",
            ));
        }
        let mut w = CsvWriter {
            out: BufWriter::new(writer),
            columns: header.len(),
            rows: 0,
        };
        let fields: Vec<Field> = header.iter().map(|h| Field::Text(h)).collect();
        w.write_fields(&fields)?;
        Ok(w)
    }

    /// Writes one row of mixed fields.
    pub fn write_row(&mut self, fields: &[Field]) -> io::Result<()> {
        if fields.len() != self.columns {
            return Err(io::Error::new(
                io::ErrorKind::InvalidInput,
                format!(
                    "CSV row has {} fields, header has {}",
                    fields.len(),
                    self.columns
                ),
            ));
        }
        self.write_fields(fields)?;
        self.rows += 1;
        Ok(())
    }

    /// Writes one row of numbers.
    pub fn write_values(&mut self, values: &[f64]) -> io::Result<()> {
        let fields: Vec<Field> = values.iter().map(|&v| Field::Num(v)).collect();
        self.write_row(&fields)
    }

    /// Data rows written so far (the header not counted).
    pub fn rows(&self) -> u64 {
        self.rows
    }

    /// Number of columns.
    pub fn columns(&self) -> usize {
        self.columns
    }

    /// Pushes buffered rows to the underlying writer.
    pub fn flush(&mut self) -> io::Result<()> {
        self.out.flush()
    }

    /// Flushes and returns the underlying writer.
    pub fn finish(self) -> io::Result<W> {
        self.out.into_inner().map_err(|e| e.into_error())
    }

    fn write_fields(&mut self, fields: &[Field]) -> io::Result<()> {
        for (i, field) in fields.iter().enumerate() {
            if i > 0 {
                self.out.write_all(b",")?;
            }
            match *field {
                Field::Num(v) => write!(self.out, "{v}")?,
                Field::Int(v) => write!(self.out, "{v}")?,
                Field::Text(s) => write_text(&mut self.out, s)?,
            }
        }
        self.out.write_all(b"\n")
    }
}

fn write_text<W: Write>(out: &mut W, s: &str) -> io::Result<()> {
    if s.contains([',', '"', '\n', '\r']) {
        out.write_all(b"\"")?;
        out.write_all(s.replace('"', "\"\"").as_bytes())?;
        out.write_all(b"\"")
    } else {
        out.write_all(s.as_bytes())
    }
}
