//! Raster densities: exact moments, agreement with uniform, convergence, and
//! the CSV / PGM / PNG loaders with their error messages.

use std::path::Path;
use trustcov::density::{
    polygon_area_moments, read_raster_file, Density, DensityError, Moments, Raster, RasterGrid,
    Uniform,
};
use trustcov::Vec2;

mod common;
use common::{rect, rel};

fn sample_raster() -> Raster {
    // 6 x 4 pixels of size 0.5 x 1 over [1, 4] x [0, 4].
    let values: Vec<f64> = (0..24)
        .map(|k| (k % 7) as f64 + 0.5 * (k / 6) as f64)
        .collect();
    Raster::new(6, 4, Vec2::new(1.0, 0.0), Vec2::new(4.0, 4.0), values).unwrap()
}

#[test]
fn whole_pixel_polygons_give_the_exact_sum() {
    let r = sample_raster();
    // Columns 1..=3, rows 1..=2: x in [1.5, 3.0], y in [1, 3].
    let poly = rect(1.5, 1.0, 3.0, 3.0);
    let o = Vec2::new(-1.0, 2.0);
    let mut want = Moments::ZERO;
    for j in 1..=2 {
        for i in 1..=3 {
            let x0 = 1.0 + 0.5 * i as f64;
            let y0 = j as f64;
            let m = polygon_area_moments(&rect(x0, y0, x0 + 0.5, y0 + 1.0), o);
            let v = r.pixel(i, j);
            want += Moments {
                mass: v * m.mass,
                first: m.first * v,
                second: v * m.second,
            };
        }
    }
    let got = r.moments(&poly, o);
    assert!(rel(got.mass, want.mass) < 1e-14);
    assert!((got.first - want.first).norm() < 1e-13 * want.first.norm());
    assert!(rel(got.second, want.second) < 1e-14);
    // Mass is the plain sum of pixel values times the pixel area.
    let sum: f64 = (1..=2)
        .flat_map(|j| (1..=3).map(move |i| (i, j)))
        .map(|(i, j)| r.pixel(i, j))
        .sum();
    assert!(rel(got.mass, 0.5 * sum) < 1e-14);
}

#[test]
fn a_triangle_across_pixels_matches_a_fine_hand_sum() {
    // Two pixels: left value 1, right value 3, over [0, 2] x [0, 1].
    let r = Raster::new(
        2,
        1,
        Vec2::new(0.0, 0.0),
        Vec2::new(2.0, 1.0),
        vec![1.0, 3.0],
    )
    .unwrap();
    let tri = [
        Vec2::new(0.0, 0.0),
        Vec2::new(2.0, 0.0),
        Vec2::new(0.0, 1.0),
    ];
    // Left part: trapezoid x in [0,1] under y = 1 - x/2: area 0.75; right: triangle area 0.25.
    let m = r.moments(&tri, Vec2::ZERO);
    assert!(rel(m.mass, 0.75 + 3.0 * 0.25) < 1e-15);
}

#[test]
fn constant_raster_equals_uniform() {
    let r = Raster::new(
        9,
        7,
        Vec2::new(0.0, 0.0),
        Vec2::new(10.0, 5.0),
        vec![1.7; 63],
    )
    .unwrap();
    let u = Uniform { value: 1.7 };
    let poly = [
        Vec2::new(0.3, 0.2),
        Vec2::new(9.1, 1.0),
        Vec2::new(8.0, 4.9),
        Vec2::new(1.0, 3.0),
    ];
    for o in [Vec2::ZERO, Vec2::new(5.0, 2.0), Vec2::new(-20.0, 30.0)] {
        let (a, b) = (r.moments(&poly, o), u.moments(&poly, o));
        assert!(rel(a.mass, b.mass) < 1e-13);
        assert!((a.first - b.first).norm() < 1e-12 * b.first.norm().max(b.mass));
        assert!(rel(a.second, b.second) < 1e-12);
    }
    assert_eq!(r.value(Vec2::new(3.0, 3.0)), 1.7);
}

#[test]
fn sampled_raster_converges_to_the_function() {
    // phi(x, y) = 1 + x + y^2 on [0, 1]^2; exact mass over the triangle
    // (0,0), (1,0), (0,1): 1/2 + 1/6 + 1/12 = 3/4.
    let f = |x: f64, y: f64| 1.0 + x + y * y;
    let tri = [
        Vec2::new(0.0, 0.0),
        Vec2::new(1.0, 0.0),
        Vec2::new(0.0, 1.0),
    ];
    let mut errors = vec![];
    for n in [8usize, 16, 32, 64] {
        let mut values = vec![];
        for j in 0..n {
            for i in 0..n {
                values.push(f((i as f64 + 0.5) / n as f64, (j as f64 + 0.5) / n as f64));
            }
        }
        let r = Raster::new(n, n, Vec2::ZERO, Vec2::new(1.0, 1.0), values).unwrap();
        errors.push(rel(r.moments(&tri, Vec2::ZERO).mass, 0.75));
    }
    for w in errors.windows(2) {
        assert!(w[1] < 0.7 * w[0], "{errors:?}");
    }
    assert!(errors[3] < 1e-3, "{errors:?}");
}

#[test]
fn value_picks_a_deterministic_pixel() {
    let r = Raster::new(
        2,
        2,
        Vec2::ZERO,
        Vec2::new(2.0, 2.0),
        vec![1.0, 2.0, 3.0, 4.0],
    )
    .unwrap();
    assert_eq!(r.value(Vec2::new(0.5, 0.5)), 1.0);
    assert_eq!(r.value(Vec2::new(1.5, 0.5)), 2.0);
    assert_eq!(r.value(Vec2::new(0.5, 1.5)), 3.0);
    // Interior boundaries belong to the pixel above / to the right.
    assert_eq!(r.value(Vec2::new(1.0, 1.0)), 4.0);
    // The outer edges belong to the last pixels; outside points clamp.
    assert_eq!(r.value(Vec2::new(2.0, 2.0)), 4.0);
    assert_eq!(r.value(Vec2::new(-1.0, 5.0)), 3.0);
    assert!(Raster::new(
        2,
        2,
        Vec2::ZERO,
        Vec2::new(2.0, 2.0),
        vec![1.0, -2.0, 3.0, 4.0]
    )
    .is_err());
    assert!(Raster::new(
        2,
        2,
        Vec2::ZERO,
        Vec2::new(2.0, 2.0),
        vec![1.0, f64::NAN, 3.0, 4.0]
    )
    .is_err());
    assert!(Raster::new(2, 1, Vec2::ZERO, Vec2::new(2.0, 2.0), vec![1.0, 2.0, 3.0]).is_err());
}

fn write(dir: &Path, name: &str, bytes: &[u8]) -> std::path::PathBuf {
    let p = dir.join(name);
    std::fs::write(&p, bytes).unwrap();
    p
}

fn err_text(r: Result<RasterGrid, DensityError>) -> String {
    r.expect_err("should fail").to_string()
}

#[test]
fn csv_round_trip_and_orientation() {
    let dir = tempfile::tempdir().unwrap();
    let p = write(dir.path(), "a.csv", b"1, 2, 3\n4,5,6.5\n\n");
    let g = read_raster_file(&p).unwrap();
    assert_eq!((g.width, g.height), (3, 2));
    assert_eq!(g.values, vec![1.0, 2.0, 3.0, 4.0, 5.0, 6.5]);
    // The first line is the top row.
    let r = Raster::from_grid(&g, 2.0, 0.5, Vec2::ZERO, Vec2::new(3.0, 2.0)).unwrap();
    assert_eq!(r.value(Vec2::new(0.5, 1.5)), 2.5);
    assert_eq!(r.value(Vec2::new(2.5, 0.5)), 13.5);
}

#[test]
fn csv_errors_name_line_and_column() {
    let dir = tempfile::tempdir().unwrap();
    let cases: [(&[u8], &str); 5] = [
        (b"1,2\n3,-4\n", "line 2, column 2: value -4 is negative"),
        (b"1,2\n3,NaN\n", "line 2, column 2: value is NaN"),
        (b"1,x\n", "line 1, column 2: `x` is not a number"),
        (b"1,2\n3\n", "line 2 has 1 values, but the first row has 2"),
        (b"\n  \n", "no values"),
    ];
    for (k, (text, needle)) in cases.iter().enumerate() {
        let p = write(dir.path(), &format!("bad{k}.csv"), text);
        let e = err_text(read_raster_file(&p));
        assert!(e.contains(needle), "{e}");
        assert!(e.contains(&format!("bad{k}.csv")), "{e}");
    }
    let e = err_text(read_raster_file(&dir.path().join("missing.csv")));
    assert!(
        e.contains("cannot read") && e.contains("missing.csv"),
        "{e}"
    );
}

#[test]
fn pgm_ascii_and_binary_round_trip() {
    let dir = tempfile::tempdir().unwrap();
    let p2 = write(
        dir.path(),
        "a.pgm",
        b"P2\n# a comment\n3 2\n10\n0 5 10\n# mid\n2 4 6\n",
    );
    let g = read_raster_file(&p2).unwrap();
    assert_eq!((g.width, g.height), (3, 2));
    assert_eq!(g.values, vec![0.0, 0.5, 1.0, 0.2, 0.4, 0.6]);
    let mut p5 = b"P5 2 2 255\n".to_vec();
    p5.extend_from_slice(&[0, 51, 255, 102]);
    let g = read_raster_file(&write(dir.path(), "b.pgm", &p5)).unwrap();
    assert_eq!(g.values, vec![0.0, 0.2, 1.0, 0.4]);
    let mut p5 = b"P5\n2 1\n65535\n".to_vec();
    p5.extend_from_slice(&[0xff, 0xff, 0x80, 0x00]);
    let g = read_raster_file(&write(dir.path(), "c.pgm", &p5)).unwrap();
    assert_eq!(g.values, vec![1.0, 32768.0 / 65535.0]);
}

#[test]
fn pgm_errors() {
    let dir = tempfile::tempdir().unwrap();
    let cases: [(&[u8], &str); 6] = [
        (b"P3\n1 1\n1\n1 1 1\n", "not a greyscale PGM"),
        (
            b"P2\n2 2\n10\n1 2\n3 11\n",
            "line 5 (row 2, column 2): sample 11 exceeds maxval 10",
        ),
        (b"P2\n2 2\n10\n1 2\n3\n", "ends at row 2, column 2"),
        (
            b"P2\n2 2\n10\n1 2\n3 -1\n",
            "line 5 (row 2, column 2): sample `-1`",
        ),
        (b"P2\n0 2\n10\n", "empty"),
        (b"P5\n2 2\n255\n\x01\x02", "too short"),
    ];
    for (k, (bytes, needle)) in cases.iter().enumerate() {
        let e = err_text(read_raster_file(&write(
            dir.path(),
            &format!("bad{k}.pgm"),
            bytes,
        )));
        assert!(e.contains(needle), "{k}: {e}");
    }
}

fn write_png(
    path: &Path,
    w: u32,
    h: u32,
    color: png::ColorType,
    depth: png::BitDepth,
    data: &[u8],
) {
    let file = std::fs::File::create(path).unwrap();
    let mut enc = png::Encoder::new(std::io::BufWriter::new(file), w, h);
    enc.set_color(color);
    enc.set_depth(depth);
    let mut writer = enc.write_header().unwrap();
    writer.write_image_data(data).unwrap();
}

#[test]
fn png_round_trips() {
    use png::{BitDepth, ColorType};
    let dir = tempfile::tempdir().unwrap();
    // A `w` x `h` PNG of `data`, read back as a raster grid.
    let read = |name: &str, (w, h): (u32, u32), color, depth, data: &[u8]| {
        let p = dir.path().join(name);
        write_png(&p, w, h, color, depth, data);
        read_raster_file(&p).unwrap()
    };
    let g = read(
        "g8.png",
        (2, 2),
        ColorType::Grayscale,
        BitDepth::Eight,
        &[0, 255, 51, 102],
    );
    assert_eq!(g.values, vec![0.0, 1.0, 0.2, 0.4]);

    let g = read(
        "g16.png",
        (2, 1),
        ColorType::Grayscale,
        BitDepth::Sixteen,
        &[0xff, 0xff, 0x00, 0x01],
    );
    assert_eq!(g.values, vec![1.0, 1.0 / 65535.0]);

    let g = read(
        "rgb.png",
        (2, 1),
        ColorType::Rgb,
        BitDepth::Eight,
        &[255, 0, 0, 10, 20, 30],
    );
    assert!((g.values[0] - 0.299).abs() < 1e-12);
    assert!((g.values[1] - (0.299 * 10.0 + 0.587 * 20.0 + 0.114 * 30.0) / 255.0).abs() < 1e-12);

    let g = read(
        "rgba.png",
        (1, 2),
        ColorType::Rgba,
        BitDepth::Eight,
        &[0, 255, 0, 7, 0, 0, 255, 255],
    );
    assert_eq!((g.width, g.height), (1, 2));
    assert!((g.values[0] - 0.587).abs() < 1e-12 && (g.values[1] - 0.114).abs() < 1e-12);

    let bad = write(dir.path(), "bad.png", b"\x89PNG\r\n\x1a\nnot really");
    assert!(err_text(read_raster_file(&bad)).contains("invalid PNG"));
}
