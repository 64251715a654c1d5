//! Amplitude spectrum: sinusoids on and between bins, two tones, orders.

use planetary_gear::analysis::spectrum::{amplitude_spectrum, to_orders};
use std::f64::consts::PI;

const FS: f64 = 1000.0;
const N: usize = 4096;

fn tone(a: f64, f: f64, phase: f64, n: usize) -> Vec<f64> {
    (0..n)
        .map(|i| a * (2.0 * PI * f * i as f64 / FS + phase).cos())
        .collect()
}

fn argmax(v: &[f64]) -> usize {
    (0..v.len()).max_by(|&i, &j| v[i].total_cmp(&v[j])).unwrap()
}

#[test]
fn sinusoid_on_a_bin() {
    let df = FS / N as f64;
    let f = 123.0 * df;
    let sig: Vec<f64> = tone(2.5, f, 0.7, N).iter().map(|x| x + 10.0).collect();
    let s = amplitude_spectrum(&sig, FS);
    assert_eq!(s.frequencies.len(), N / 2 + 1);
    assert!((s.resolution - df).abs() < 1e-12);
    let k = argmax(&s.amplitudes);
    assert_eq!(k, 123);
    assert!(
        (s.amplitudes[k] - 2.5).abs() < 1e-3 * 2.5,
        "raw peak {}",
        s.amplitudes[k]
    );
    // Mean removed.
    assert!(s.amplitudes[0] < 1e-9);
    let p = s.peaks(1, 0.0)[0];
    assert!((p.frequency - f).abs() < 0.01 * df);
    assert!((p.amplitude - 2.5).abs() < 0.01 * 2.5);
}

#[test]
fn sinusoid_between_bins() {
    let df = FS / N as f64;
    for frac in [0.25, 0.5, 0.8] {
        let f = (200.0 + frac) * df;
        let s = amplitude_spectrum(&tone(1.3, f, 0.2, N), FS);
        let raw = s.amplitudes[argmax(&s.amplitudes)];
        // Hann scalloping: between 0.85 A and A before correction.
        assert!(raw > 0.84 * 1.3 && raw < 1.3, "raw {raw} at +{frac} bin");
        let p = s.peaks(1, 0.0)[0];
        assert!(
            (p.frequency - f).abs() < 0.05 * df,
            "f {} vs {f}",
            p.frequency
        );
        assert!(
            (p.amplitude - 1.3).abs() < 0.01 * 1.3,
            "A {} at +{frac} bin",
            p.amplitude
        );
    }
}

#[test]
fn odd_length_signal() {
    let n = 3001;
    let f = 47.3;
    let s = amplitude_spectrum(&tone(0.8, f, 1.0, n), FS);
    assert_eq!(s.amplitudes.len(), n / 2 + 1);
    let p = s.peaks(1, 0.0)[0];
    assert!((p.frequency - f).abs() < 0.1 * s.resolution);
    assert!((p.amplitude - 0.8).abs() < 0.02 * 0.8);
}

#[test]
fn two_close_tones_are_resolved() {
    // 3 Hz apart = 12 bins; the weaker one 6 dB down.
    let sig: Vec<f64> = tone(1.0, 50.0, 0.0, N)
        .iter()
        .zip(tone(0.5, 53.0, 1.0, N))
        .map(|(a, b)| a + b)
        .collect();
    let s = amplitude_spectrum(&sig, FS);
    let peaks = s.peaks(2, 0.0);
    assert_eq!(peaks.len(), 2);
    assert!(
        (peaks[0].frequency - 50.0).abs() < s.resolution,
        "{:?}",
        peaks[0]
    );
    assert!(
        (peaks[1].frequency - 53.0).abs() < s.resolution,
        "{:?}",
        peaks[1]
    );
    assert!((peaks[0].amplitude - 1.0).abs() < 0.03);
    assert!((peaks[1].amplitude - 0.5).abs() < 0.03 * 0.5 + 0.01);
    // Between them the spectrum dips well below the weaker tone.
    let (k0, k1) = (peaks[0].bin, peaks[1].bin);
    let dip = s.amplitudes[k0.min(k1)..=k0.max(k1)]
        .iter()
        .cloned()
        .fold(f64::INFINITY, f64::min);
    assert!(dip < 0.1 * 0.5, "dip {dip}");
}

#[test]
fn orders_of_a_mesh_frequency() {
    let mesh = 25.0;
    let sig: Vec<f64> = tone(1.0, mesh, 0.0, N)
        .iter()
        .zip(tone(0.3, 2.0 * mesh, 0.5, N))
        .map(|(a, b)| a + b)
        .collect();
    let s = amplitude_spectrum(&sig, FS);
    let orders = s.orders(mesh);
    assert_eq!(orders.len(), s.frequencies.len());
    let peaks = s.peaks(2, 0.1);
    let o: Vec<f64> = to_orders(&peaks.iter().map(|p| p.frequency).collect::<Vec<_>>(), mesh);
    assert!(
        (o[0] - 1.0).abs() < 0.01 && (o[1] - 2.0).abs() < 0.01,
        "{o:?}"
    );
    // The min_amplitude filter removes everything below it.
    assert!(s.peaks(10, 0.5).iter().all(|p| p.amplitude >= 0.5));
    assert_eq!(s.peaks(10, 0.5).len(), 1);
}

#[test]
fn degenerate_inputs() {
    assert!(amplitude_spectrum(&[], FS).amplitudes.is_empty());
    assert!(amplitude_spectrum(&[1.0], FS).amplitudes.is_empty());
    let flat = amplitude_spectrum(&[3.0; 64], FS);
    assert!(flat.amplitudes.iter().all(|&a| a < 1e-12));
    assert!(flat.peaks(3, 1e-9).is_empty());
}
