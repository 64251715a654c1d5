//! PNG chart helpers: files are written, are PNGs of the requested size, and the
//! rendered pixels are not blank.

use planetary_gear::analysis::plot::{
    heat_map, line_chart, render, save_png, scatter_chart, Grid, Labels, Panel, Points, Series,
    PALETTE,
};
use std::path::PathBuf;

fn out(name: &str) -> PathBuf {
    let dir = PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join("analysis_plot");
    std::fs::create_dir_all(&dir).unwrap();
    let p = dir.join(name);
    let _ = std::fs::remove_file(&p);
    p
}

/// Checks the PNG signature, the IHDR size, and a non-trivial file size.
fn check_png(path: &PathBuf, size: (u32, u32)) {
    let bytes = std::fs::read(path).expect("PNG written");
    assert_eq!(&bytes[..8], b"\x89PNG\r\n\x1a\n", "PNG signature");
    assert_eq!(&bytes[12..16], b"IHDR");
    let w = u32::from_be_bytes(bytes[16..20].try_into().unwrap());
    let h = u32::from_be_bytes(bytes[20..24].try_into().unwrap());
    assert_eq!((w, h), size);
    // A blank white image of this size compresses to well under 5 kB.
    assert!(bytes.len() > 5_000, "only {} bytes", bytes.len());
}

/// Fraction of pixels that are not white, and whether `colour` occurs.
fn coverage(rgb: &[u8]) -> f64 {
    let px = rgb.chunks(3).filter(|p| p != &[255, 255, 255]).count();
    px as f64 / (rgb.len() / 3) as f64
}

fn has_colour(rgb: &[u8], c: (u8, u8, u8)) -> bool {
    rgb.chunks(3).any(|p| p == [c.0, c.1, c.2])
}

fn sine_data() -> (Vec<f64>, Vec<f64>, Vec<f64>) {
    let x: Vec<f64> = (0..400).map(|i| i as f64 * 0.05).collect();
    let a = x.iter().map(|t| t.sin()).collect();
    let b = x.iter().map(|t| 0.5 * (2.0 * t).cos()).collect();
    (x, a, b)
}

#[test]
fn line_chart_png() {
    let (x, a, b) = sine_data();
    let series = [
        Series {
            name: "sin t",
            x: &x,
            y: &a,
        },
        Series {
            name: "cos 2t / 2",
            x: &x,
            y: &b,
        },
    ];
    let labels = Labels {
        title: "Two series",
        x: "t [s]",
        y: "value",
    };
    let path = out("line.png");
    line_chart(&path, (640, 400), labels, &series).unwrap();
    check_png(&path, (640, 400));
    let rgb = render(
        (640, 400),
        (1, 1),
        &[Panel::Lines {
            labels,
            series: &series,
        }],
    )
    .unwrap();
    let c = coverage(&rgb);
    assert!(c > 0.01 && c < 0.6, "coverage {c}");
    // Both series colours are drawn.
    for col in &PALETTE[..2] {
        assert!(
            has_colour(&rgb, (col.0, col.1, col.2)),
            "colour {col:?} missing"
        );
    }
}

#[test]
fn text_is_rendered_with_the_embedded_font() {
    // Same chart with and without title/axis labels: text adds dark pixels.
    let (x, a, _) = sine_data();
    let series = [Series {
        name: "",
        x: &x,
        y: &a,
    }];
    let dark = |rgb: &[u8]| rgb.chunks(3).filter(|p| p.iter().all(|&v| v < 100)).count();
    let bare = render(
        (500, 300),
        (1, 1),
        &[Panel::Lines {
            labels: Labels::default(),
            series: &series,
        }],
    )
    .unwrap();
    let labelled = Labels {
        title: "A rather long title text",
        x: "horizontal axis",
        y: "vertical axis",
    };
    let with = render(
        (500, 300),
        (1, 1),
        &[Panel::Lines {
            labels: labelled,
            series: &series,
        }],
    )
    .unwrap();
    assert!(
        dark(&with) > dark(&bare) + 300,
        "{} vs {}",
        dark(&with),
        dark(&bare)
    );
}

#[test]
fn scatter_chart_by_class_png() {
    // A bifurcation-diagram-like cloud with three classes.
    let mut x = Vec::new();
    let mut y = Vec::new();
    let mut class = Vec::new();
    for i in 0..300 {
        let p = i as f64 / 300.0;
        for k in 0..8 {
            x.push(p);
            y.push((p * 7.0 + k as f64).sin());
            class.push(if p < 0.3 {
                0
            } else if p < 0.7 {
                1
            } else {
                2
            });
        }
    }
    let names = ["period-1", "quasi-periodic", "chaotic"];
    let points = Points {
        x: &x,
        y: &y,
        class: Some(&class),
        class_names: &names,
        radius: 1,
    };
    let labels = Labels {
        title: "Classes",
        x: "parameter",
        y: "X",
    };
    let path = out("scatter.png");
    scatter_chart(&path, (640, 480), labels, points).unwrap();
    check_png(&path, (640, 480));
    let rgb = render((640, 480), (1, 1), &[Panel::Scatter { labels, points }]).unwrap();
    assert!(coverage(&rgb) > 0.02);
    for col in &PALETTE[..3] {
        assert!(
            has_colour(&rgb, (col.0, col.1, col.2)),
            "class colour {col:?} missing"
        );
    }
    // Single-pixel points, no classes.
    let plain = Points {
        x: &x,
        y: &y,
        class: None,
        class_names: &[],
        radius: 0,
    };
    let rgb = render(
        (400, 300),
        (1, 1),
        &[Panel::Scatter {
            labels,
            points: plain,
        }],
    )
    .unwrap();
    assert!(has_colour(&rgb, (PALETTE[0].0, PALETTE[0].1, PALETTE[0].2)));
}

#[test]
fn heat_map_png() {
    let xs: Vec<f64> = (0..120).map(|i| i as f64 * 0.05).collect();
    let ys: Vec<f64> = (0..40).map(|j| j as f64).collect();
    let mut v = Vec::new();
    for &yv in &ys {
        for &xv in &xs {
            // A ridge that moves with y, over a floor 5 decades down.
            let d: f64 = xv - 1.0 - 0.1 * yv;
            v.push(1e-5 + (-(d * d) / 0.01).exp());
        }
    }
    let grid = Grid {
        x: &xs,
        y: &ys,
        values: &v,
        decades: 4.0,
        value_label: "amplitude",
        overlay: &[],
    };
    let labels = Labels {
        title: "Waterfall",
        x: "order",
        y: "speed",
    };
    let path = out("heat.png");
    heat_map(&path, (700, 450), labels, grid).unwrap();
    check_png(&path, (700, 450));
    let rgb = render((700, 450), (1, 1), &[Panel::HeatMap { labels, grid }]).unwrap();
    // Floor (darkest colour) and ridge (brightest) are both present.
    assert!(has_colour(&rgb, (68, 1, 84)), "floor colour missing");
    assert!(has_colour(&rgb, (253, 231, 37)), "peak colour missing");
    assert!(coverage(&rgb) > 0.3);
    // Mismatched sizes are an error, not a panic.
    let bad = Grid {
        values: &v[..10],
        ..grid
    };
    assert!(render((300, 200), (1, 1), &[Panel::HeatMap { labels, grid: bad }]).is_err());
}

#[test]
fn three_panel_figure_png() {
    let (x, a, b) = sine_data();
    let series = [Series {
        name: "a",
        x: &x,
        y: &a,
    }];
    let points = Points {
        x: &a,
        y: &b,
        class: None,
        class_names: &[],
        radius: 1,
    };
    let xs: Vec<f64> = (0..10).map(f64::from).collect();
    let v: Vec<f64> = (0..100).map(|i| 1.0 + i as f64).collect();
    let grid = Grid {
        x: &xs,
        y: &xs,
        values: &v,
        decades: 2.0,
        value_label: "v",
        overlay: &[],
    };
    let panels = [
        Panel::Lines {
            labels: Labels {
                title: "time",
                x: "t",
                y: "x",
            },
            series: &series,
        },
        Panel::Scatter {
            labels: Labels {
                title: "phase",
                x: "x",
                y: "v",
            },
            points,
        },
        Panel::HeatMap {
            labels: Labels {
                title: "map",
                x: "i",
                y: "j",
            },
            grid,
        },
    ];
    let path = out("panels.png");
    save_png(&path, (1200, 400), (1, 3), &panels).unwrap();
    check_png(&path, (1200, 400));
    let rgb = render((1200, 400), (1, 3), &panels).unwrap();
    // Every third of the picture has content.
    for third in 0..3 {
        let nonwhite = (0..400)
            .flat_map(|row| (third * 400..(third + 1) * 400).map(move |col| (row * 1200 + col) * 3))
            .filter(|&i| rgb[i..i + 3] != [255, 255, 255])
            .count();
        assert!(nonwhite > 2_000, "panel {third}: {nonwhite}");
    }
    // Too many panels for the layout.
    assert!(render((400, 400), (1, 2), &panels).is_err());
    // The file holds what was rendered, and a failed write names the file.
    let decoded = image::open(&path).unwrap().to_rgb8().into_raw();
    assert!(decoded == rgb, "the PNG is not the rendered picture");
    let nowhere = out("missing-folder").join("panels.png");
    let e = save_png(&nowhere, (1200, 400), (1, 3), &panels).unwrap_err();
    assert!(
        e.to_string().starts_with(&format!(
            "plot failed: cannot write {}: ",
            nowhere.display()
        )),
        "{e}"
    );
}

#[test]
fn legend_lists_only_classes_that_occur() {
    // Three class names, but only class 0 has points: the colours of classes 1 and
    // 2 must not appear (no legend entry for them).
    let x: Vec<f64> = (0..30).map(f64::from).collect();
    let y: Vec<f64> = x.iter().map(|v| v * v).collect();
    let class = vec![0usize; 30];
    let panel = Panel::Scatter {
        labels: Labels::default(),
        points: Points {
            x: &x,
            y: &y,
            class: Some(&class),
            class_names: &["a", "b", "c"],
            radius: 3,
        },
    };
    let rgb = render((500, 400), (1, 1), &[panel]).unwrap();
    let (c0, c1, c2) = (PALETTE[0], PALETTE[1], PALETTE[2]);
    assert!(has_colour(&rgb, (c0.0, c0.1, c0.2)));
    assert!(!has_colour(&rgb, (c1.0, c1.1, c1.2)));
    assert!(!has_colour(&rgb, (c2.0, c2.1, c2.2)));
}

#[test]
fn heat_map_overlay_is_drawn() {
    let xs: Vec<f64> = (0..50).map(|i| i as f64).collect();
    let ys: Vec<f64> = (0..20).map(|j| j as f64).collect();
    let v = vec![1.0; xs.len() * ys.len()];
    let (lx, ly) = (vec![0.0, 49.0], vec![10.0, 10.0]);
    let overlay = [Series {
        name: "line",
        x: &lx,
        y: &ly,
    }];
    let grid = |overlay| Grid {
        x: &xs,
        y: &ys,
        values: &v,
        decades: 2.0,
        value_label: "v",
        overlay,
    };
    let red = (255, 40, 40);
    let with = render(
        (500, 400),
        (1, 1),
        &[Panel::HeatMap {
            labels: Labels::default(),
            grid: grid(&overlay),
        }],
    )
    .unwrap();
    assert!(has_colour(&with, red));
    let without = render(
        (500, 400),
        (1, 1),
        &[Panel::HeatMap {
            labels: Labels::default(),
            grid: grid(&[]),
        }],
    )
    .unwrap();
    assert!(!has_colour(&without, red));
}
