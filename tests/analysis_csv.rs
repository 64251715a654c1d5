//! Streaming CSV writer: rows read back equal.

use planetary_gear::analysis::csv::{CsvWriter, Field};
use std::path::PathBuf;

/// Independent RFC 4180 reader (quoted fields, doubled quotes).
fn parse(text: &str) -> Vec<Vec<String>> {
    let mut rows = Vec::new();
    let mut row = Vec::new();
    let mut field = String::new();
    let mut quoted = false;
    let mut chars = text.chars().peekable();
    while let Some(c) = chars.next() {
        match (quoted, c) {
            (true, '"') if chars.peek() == Some(&'"') => {
                chars.next();
                field.push('"');
            }
            (true, '"') => quoted = false,
            (true, c) => field.push(c),
            (false, '"') => quoted = true,
            (false, ',') => row.push(std::mem::take(&mut field)),
            (false, '\n') => {
                row.push(std::mem::take(&mut field));
                rows.push(std::mem::take(&mut row));
            }
            (false, c) => field.push(c),
        }
    }
    assert!(
        field.is_empty() && row.is_empty(),
        "last line not terminated"
    );
    rows
}

#[test]
fn rows_read_back_equal() {
    let values = [
        0.1,
        -2.5e-300,
        std::f64::consts::PI,
        f64::MAX,
        f64::MIN_POSITIVE,
        -0.0,
        1e21,
        123456789.0,
        f64::NAN,
        f64::INFINITY,
        f64::NEG_INFINITY,
    ];
    let labels = ["period-1", "a,b", "say \"hi\"", "line\nbreak", ""];
    let path = PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join("analysis_csv_roundtrip.csv");
    let mut w = CsvWriter::create(&path, &["i", "value", "label"]).unwrap();
    let mut expected = Vec::new();
    for (i, &v) in values.iter().enumerate() {
        let label = labels[i % labels.len()];
        w.write_row(&[Field::from(i), v.into(), label.into()])
            .unwrap();
        expected.push((i, v, label));
    }
    assert_eq!(w.rows(), values.len() as u64);
    w.finish().unwrap();

    let rows = parse(&std::fs::read_to_string(&path).unwrap());
    assert_eq!(rows[0], ["i", "value", "label"]);
    assert_eq!(rows.len(), values.len() + 1);
    for (row, (i, v, label)) in rows[1..].iter().zip(expected) {
        assert_eq!(row.len(), 3);
        assert_eq!(row[0].parse::<usize>().unwrap(), i);
        let back: f64 = row[1].parse().unwrap();
        if v.is_nan() {
            assert!(back.is_nan());
        } else {
            assert_eq!(back.to_bits(), v.to_bits(), "{} vs {v}", row[1]);
        }
        assert_eq!(row[2], label);
    }
}

#[test]
fn streams_to_disk_with_flush() {
    let path = PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join("analysis_csv_stream.csv");
    let mut w = CsvWriter::create(&path, &["a", "b"]).unwrap();
    for k in 0..10_000 {
        w.write_values(&[k as f64, (k as f64).sqrt()]).unwrap();
    }
    w.flush().unwrap();
    // Visible on disk while the writer is still open.
    let rows = parse(&std::fs::read_to_string(&path).unwrap());
    assert_eq!(rows.len(), 10_001);
    assert_eq!(rows[10_000][1].parse::<f64>().unwrap(), 9999f64.sqrt());
    w.write_values(&[-1.0, -2.0]).unwrap();
    drop(w); // dropping flushes too
    assert_eq!(
        parse(&std::fs::read_to_string(&path).unwrap()).len(),
        10_002
    );
}

#[test]
fn wrong_field_count_is_an_error() {
    let mut w = CsvWriter::new(Vec::new(), &["x", "y"]).unwrap();
    assert!(w.write_values(&[1.0]).is_err());
    assert!(w.write_values(&[1.0, 2.0, 3.0]).is_err());
    w.write_values(&[1.0, 2.0]).unwrap();
    assert_eq!(w.columns(), 2);
    let bytes = w.finish().unwrap();
    assert_eq!(String::from_utf8(bytes).unwrap(), "x,y\n1,2\n");
    assert!(CsvWriter::new(Vec::new(), &[]).is_err());
}
