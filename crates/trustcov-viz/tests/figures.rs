//! The figures, animation and report of run and comparison folders: produced,
//! well formed, and containing what they must.

mod common;

use common::*;
use std::path::Path;
use trustcov::simulation::records::Summary;
use trustcov_viz::testing::{write_compare_fixture, write_run_fixture, FixtureSpec};
use trustcov_viz::{plot_compare_with, plot_run_with, PlotOptions};

fn small_spec(n: usize, steps: usize) -> FixtureSpec {
    let mut s = FixtureSpec::paper_a_like(n, steps);
    s.t_end = 20.0;
    s.gain = 0.4;
    s.trust_rate = 0.3;
    s
}

fn opts(max_frames: usize) -> PlotOptions {
    PlotOptions {
        max_frames,
        ..PlotOptions::default()
    }
}

fn summary(dir: &Path) -> Summary {
    serde_json::from_str(&std::fs::read_to_string(dir.join("summary.json")).unwrap()).unwrap()
}

fn svg(dir: &Path, name: &str) -> Vec<(String, String)> {
    let text = std::fs::read_to_string(dir.join(name)).unwrap();
    assert!(!text.contains("NaN"), "{name} contains NaN");
    xml_elements(&text, "svg")
}

#[test]
fn run_folder_gets_every_file_well_formed() {
    let tmp = tempfile::tempdir().unwrap();
    let dir = tmp.path();
    write_run_fixture(dir, &small_spec(5, 30)).unwrap();
    let files = plot_run_with(dir, &opts(12)).unwrap();
    let expected = [
        "configuration.svg",
        "configuration.png",
        "cost.svg",
        "cost.png",
        "weights.svg",
        "weights.png",
        "w_minus_h.svg",
        "w_minus_h.png",
        "animation.gif",
        "report.html",
    ];
    for name in expected {
        assert!(files.contains(&dir.join(name)), "{name} not reported");
        assert!(dir.join(name).is_file(), "{name} not written");
    }
    assert_eq!(files.len(), expected.len());
    for (name, size) in [
        ("configuration.png", (1600, 860)),
        ("cost.png", (1200, 800)),
        ("weights.png", (1200, 800)),
        ("w_minus_h.png", (1200, 800)),
    ] {
        let (w, h, _, _) = decode_png(&dir.join(name));
        assert_eq!((w, h), size, "{name}");
        let svg_name = name.replace(".png", ".svg");
        let el = svg(dir, &svg_name);
        assert!(
            count(&el, "text") > 5,
            "{svg_name}: axes and labels are text"
        );
        let text = std::fs::read_to_string(dir.join(&svg_name)).unwrap();
        assert!(
            text.contains("font-family=\"sans-serif\""),
            "{svg_name} names a generic family"
        );
    }
    let (gw, gh, frames) = decode_gif(&dir.join("animation.gif"));
    assert_eq!((gw, gh), (720, 600));
    assert_eq!(
        frames, 12,
        "31 recorded steps thinned to the bound of 12 frames"
    );
    assert!(std::fs::metadata(dir.join("animation.gif")).unwrap().len() < 3_000_000);
    // No temporary files left behind.
    for entry in std::fs::read_dir(dir).unwrap() {
        let name = entry.unwrap().file_name().to_string_lossy().into_owned();
        assert!(!name.ends_with(".tmp"), "left {name}");
    }
}

#[test]
fn report_is_self_contained_and_shows_every_figure() {
    let tmp = tempfile::tempdir().unwrap();
    let dir = tmp.path();
    write_run_fixture(dir, &small_spec(4, 20)).unwrap();
    plot_run_with(dir, &opts(8)).unwrap();
    let html = std::fs::read_to_string(dir.join("report.html")).unwrap();
    assert!(html.starts_with("<!DOCTYPE html>"));
    assert!(
        !html.contains("http://") && !html.contains("https://"),
        "report refers to the network"
    );
    let without_data: String = html
        .split("base64,")
        .map(|part| part.split_once('"').map_or(part, |(_, rest)| rest))
        .collect();
    assert!(!without_data.contains("NaN"));
    assert_eq!(
        html.matches("src=\"data:image/png;base64,").count(),
        4,
        "four figures embedded"
    );
    assert_eq!(
        html.matches("src=\"data:image/gif;base64,").count(),
        1,
        "animation embedded"
    );
    for f in [
        "configuration.svg",
        "cost.svg",
        "weights.svg",
        "w_minus_h.svg",
        "animation.gif",
    ] {
        assert!(html.contains(&format!("href=\"{f}\"")), "{f} linked");
    }
    let s = summary(dir);
    assert!(html.contains(&format!("trustcov run: {}", s.scenario)));
    assert!(
        html.contains("<pre>name = &quot;fixture-a&quot;"),
        "scenario TOML shown, escaped"
    );
    // One row per robot in the robots table, numbered 1..n.
    for i in 1..=s.n {
        assert!(html.contains(&format!("<tr><td>{i}</td>")), "robot {i} row");
    }
    // The embedded PNG is the configuration file's bytes.
    use base64::Engine;
    let png = std::fs::read(dir.join("configuration.png")).unwrap();
    let b64 = base64::engine::general_purpose::STANDARD.encode(png);
    assert!(html.contains(&b64));
}

#[test]
fn configuration_has_one_polygon_per_nonempty_cell_per_panel() {
    let tmp = tempfile::tempdir().unwrap();
    let dir = tmp.path();
    plot_still(dir, &small_spec(6, 25));
    let s = summary(dir);
    let expect = owners_by_sampling(&s.initial.p, &s.initial.w, 10.0, 400)
        + owners_by_sampling(&s.final_state.p, &s.final_state.w, 10.0, 400);
    assert_eq!(expect, 12, "every cell of this fixture is non-empty");
    assert_eq!(count(&svg(dir, "configuration.svg"), "polygon"), expect);
}

#[test]
fn an_empty_cell_gets_no_polygon() {
    let tmp = tempfile::tempdir().unwrap();
    let dir = tmp.path();
    // Robot 1 sits 0.1 from robot 2, whose weight is larger by 6: robot 1's
    // power cell is empty everywhere in the 10 x 10 box.
    let mut spec = small_spec(4, 6);
    spec.p0 = vec![[5.0, 5.0], [5.1, 5.0], [2.0, 8.0], [8.0, 2.0]];
    spec.w0 = vec![0.0, 6.0, 3.0, 3.0];
    spec.h = spec.w0.clone();
    spec.gain = 0.0;
    spec.trust_rate = 0.0;
    write_run_fixture(dir, &spec).unwrap();
    plot_run_with(dir, &opts(4)).unwrap();
    let s = summary(dir);
    let owners = owners_by_sampling(&s.initial.p, &s.initial.w, 10.0, 400);
    assert_eq!(owners, 3, "sampling confirms one empty cell");
    assert!(s.initial.centroid[0].is_none());
    assert_eq!(count(&svg(dir, "configuration.svg"), "polygon"), 2 * owners);
}

#[test]
fn weights_and_w_minus_h_have_one_line_per_robot() {
    let tmp = tempfile::tempdir().unwrap();
    let dir = tmp.path();
    let n = 7;
    plot_still(dir, &small_spec(n, 15));
    for name in ["weights.svg", "w_minus_h.svg"] {
        let lines: Vec<usize> = polyline_lengths(&svg(dir, name))
            .into_iter()
            .filter(|&k| k >= 3)
            .collect();
        assert_eq!(lines.len(), n, "{name}: one line per robot");
        assert!(
            lines.iter().all(|&k| k == 16),
            "{name}: one point per recorded step"
        );
    }
    let text = std::fs::read_to_string(dir.join("weights.svg")).unwrap();
    assert!(
        text.contains("robot 2 (h = 0.20)"),
        "the low-health robot is highlighted in the legend"
    );
    for i in [1, 3, 4, 5, 6, 7] {
        assert!(
            text.contains(&format!("\nrobot {i}\n")),
            "robot {i} is in the legend, numbered as in the configuration"
        );
    }
    // Cost plot: W, S and H.
    let lines = polyline_lengths(&svg(dir, "cost.svg"))
        .into_iter()
        .filter(|&k| k >= 3)
        .count();
    assert!(lines >= 2, "W and S are lines (H is dashed)");
}

#[test]
fn chosen_highlight_is_used_and_a_bad_one_is_an_input_error() {
    let tmp = tempfile::tempdir().unwrap();
    let dir = tmp.path();
    write_run_fixture(dir, &small_spec(5, 10)).unwrap();
    let o = PlotOptions {
        animation: false,
        highlight: Some(vec![0, 3]),
        ..PlotOptions::default()
    };
    plot_run_with(dir, &o).unwrap();
    let text = std::fs::read_to_string(dir.join("weights.svg")).unwrap();
    assert!(text.contains("robot 1 (h = 1.00)") && text.contains("robot 4 (h = 1.00)"));
    assert!(!text.contains("robot 2 (h"));
    let o = PlotOptions {
        highlight: Some(vec![5]),
        ..o
    };
    let err = plot_run_with(dir, &o).unwrap_err();
    assert!(err.is_input(), "{err}");
}

#[test]
fn non_uniform_density_is_drawn_as_contours() {
    let tmp = tempfile::tempdir().unwrap();
    let (a, b) = (tmp.path().join("uniform"), tmp.path().join("gauss"));
    let spec = small_spec(4, 5);
    write_run_fixture(&a, &spec).unwrap();
    let mut g = spec.clone();
    g.density_toml = "[density]\nkind = \"gaussian-mixture\"\nfloor = 0.05\ncomponents = [ { mean = [7.5, 7.5], sigma = 1.5 }, { mean = [2.5, 2.5], sigma = 1.5 } ]\n".into();
    write_run_fixture(&b, &g).unwrap();
    let o = still_options();
    plot_run_with(&a, &o).unwrap();
    plot_run_with(&b, &o).unwrap();
    let lines = |d: &Path| count(&svg(d, "configuration.svg"), "polyline");
    assert!(
        lines(&b) >= lines(&a) + 2 * 5 * 2,
        "contour lines around both peaks in each panel"
    );
    // The contours leave their mark on the PNG near the peak at (7.5, 7.5).
    let luma = |d: &Path| {
        let (w, _, px, ch) = decode_png(&d.join("configuration.png"));
        // Probe the centre region of the right panel over many pixels.
        let mut sum = 0u64;
        for y in 200..260u32 {
            for x in 1150..1250u32 {
                let i = ((y * w + x) as usize) * ch;
                sum += px[i] as u64 + px[i + 1] as u64 + px[i + 2] as u64;
            }
        }
        sum
    };
    assert_ne!(luma(&a), luma(&b));
}

#[test]
fn png_text_is_rasterised_from_the_bundled_font() {
    let tmp = tempfile::tempdir().unwrap();
    let dir = tmp.path();
    plot_still(dir, &small_spec(3, 5));
    // The title sits in the top strip of the cost plot, where nothing else is
    // drawn: it must leave dark, anti-aliased (grey) pixels there.
    let (w, _, px, ch) = decode_png(&dir.join("cost.png"));
    let (mut dark, mut grey) = (0, 0);
    for y in 5..45u32 {
        for x in 0..w {
            let i = ((y * w + x) as usize) * ch;
            let v = px[i] as u32 + px[i + 1] as u32 + px[i + 2] as u32;
            if v < 150 {
                dark += 1;
            } else if v < 700 {
                grey += 1;
            }
        }
    }
    assert!(dark > 200, "{dark} dark pixels of title text");
    assert!(grey > 50, "{grey} anti-aliased pixels");
}

#[test]
fn plotting_is_deterministic() {
    let tmp = tempfile::tempdir().unwrap();
    let dir = tmp.path();
    write_run_fixture(dir, &small_spec(4, 10)).unwrap();
    plot_run_with(dir, &opts(6)).unwrap();
    let names = [
        "configuration.svg",
        "configuration.png",
        "weights.png",
        "animation.gif",
        "report.html",
    ];
    let first: Vec<Vec<u8>> = names
        .iter()
        .map(|n| std::fs::read(dir.join(n)).unwrap())
        .collect();
    plot_run_with(dir, &opts(6)).unwrap();
    for (n, bytes) in names.iter().zip(first) {
        assert_eq!(std::fs::read(dir.join(n)).unwrap(), bytes, "{n} changed");
    }
}

#[test]
fn compare_folder_gets_side_by_side_and_cost_overlay() {
    let tmp = tempfile::tempdir().unwrap();
    let dir = tmp.path();
    let n = 5;
    write_compare_fixture(dir, &small_spec(n, 12)).unwrap();
    let files = plot_compare_with(dir, &opts(5)).unwrap();
    for name in [
        "compare_configuration.svg",
        "compare_configuration.png",
        "compare_cost.svg",
        "compare_cost.png",
        "report.html",
    ] {
        assert!(files.contains(&dir.join(name)), "{name}");
    }
    for law in ["point", "fixed", "oracle"] {
        assert!(
            dir.join(law).join("report.html").is_file(),
            "{law} has its own report"
        );
        assert!(dir.join(law).join("configuration.png").is_file());
    }
    let fixed = summary(&dir.join("fixed"));
    let point = summary(&dir.join("point"));
    let expect = owners_by_sampling(&fixed.final_state.p, &fixed.final_state.w, 10.0, 300)
        + owners_by_sampling(&point.final_state.p, &point.final_state.w, 10.0, 300);
    assert_eq!(
        count(&svg(dir, "compare_configuration.svg"), "polygon"),
        expect
    );
    let text = std::fs::read_to_string(dir.join("compare_configuration.svg")).unwrap();
    assert!(
        text.contains("fixed weights (law &apos;fixed&apos;)")
            || text.contains("fixed weights (law 'fixed')")
    );
    let lines = polyline_lengths(&svg(dir, "compare_cost.svg"))
        .into_iter()
        .filter(|&k| k >= 3)
        .count();
    assert_eq!(lines, 2 * 3, "full and zoomed S panels, one line per law");
    let (w, h, _, _) = decode_png(&dir.join("compare_cost.png"));
    assert_eq!((w, h), (1800, 760));
    let html = std::fs::read_to_string(dir.join("report.html")).unwrap();
    assert!(!html.contains("http://") && !html.contains("https://"));
    for law in ["point", "fixed", "oracle"] {
        assert!(html.contains(&format!("href=\"{law}/report.html\"")));
        assert!(html.contains(&format!("<tr><td>{law}</td>")));
    }
    assert_eq!(html.matches("data:image/png;base64,").count(), 2);
}

#[test]
fn equal_health_highlights_the_odd_initial_weight() {
    // Scenario B: equal health, robot 3 starts with a low weight.
    let tmp = tempfile::tempdir().unwrap();
    let mut spec = small_spec(5, 8);
    spec.h = vec![1.0; 5];
    spec.w0 = vec![1.0, 1.0, 0.2, 1.0, 1.0];
    plot_still(tmp.path(), &spec);
    let text = std::fs::read_to_string(tmp.path().join("weights.svg")).unwrap();
    assert!(
        text.contains("robot 3 (w(0) = 0.20)"),
        "robot 3 highlighted"
    );
}

#[test]
fn a_single_robot_and_a_single_recorded_step_still_plot() {
    let tmp = tempfile::tempdir().unwrap();
    let mut spec = small_spec(1, 0);
    spec.t_end = 1.0;
    write_run_fixture(tmp.path(), &spec).unwrap();
    plot_run_with(tmp.path(), &opts(10)).unwrap();
    assert_eq!(count(&svg(tmp.path(), "configuration.svg"), "polygon"), 2);
    let (_, _, frames) = decode_gif(&tmp.path().join("animation.gif"));
    assert_eq!(frames, 1);
    let lines = polyline_lengths(&svg(tmp.path(), "weights.svg"));
    assert!(!lines.is_empty());
}

#[test]
fn animation_drops_frames_to_fit_its_size_bound() {
    let tmp = tempfile::tempdir().unwrap();
    let dir = tmp.path();
    write_run_fixture(dir, &small_spec(6, 30)).unwrap();
    plot_run_with(dir, &opts(31)).unwrap();
    let full = std::fs::metadata(dir.join("animation.gif")).unwrap().len() as usize;
    let (_, _, frames_full) = decode_gif(&dir.join("animation.gif"));
    assert_eq!(frames_full, 31);
    let limit = full / 3;
    let o = PlotOptions {
        max_frames: 31,
        max_animation_bytes: limit,
        ..PlotOptions::default()
    };
    plot_run_with(dir, &o).unwrap();
    let size = std::fs::metadata(dir.join("animation.gif")).unwrap().len() as usize;
    let (_, _, frames) = decode_gif(&dir.join("animation.gif"));
    assert!(
        size <= limit || frames == 2,
        "{size} bytes > {limit} with {frames} frames"
    );
    assert!(frames < frames_full);
}

/// The stroke colour and width of every polyline with at least three points
/// (the data lines, not axes or ticks or legend swatches).
fn data_lines(el: &[(String, String)]) -> Vec<(String, f64)> {
    el.iter()
        .filter(|(n, _)| n == "polyline")
        .filter(|(_, a)| attr(a, "points").unwrap().split_whitespace().count() >= 3)
        .map(|(_, a)| {
            (
                attr(a, "stroke").unwrap().to_string(),
                attr(a, "stroke-width").unwrap().parse().unwrap(),
            )
        })
        .collect()
}

#[test]
fn up_to_twelve_robots_get_a_colour_each_and_the_highlight_stands_out() {
    for n in [3usize, 7, 12] {
        let tmp = tempfile::tempdir().unwrap();
        let dir = tmp.path();
        plot_still(dir, &small_spec(n, 10));
        for name in ["weights.svg", "w_minus_h.svg"] {
            let lines = data_lines(&svg(dir, name));
            assert_eq!(lines.len(), n, "{name}: one line per robot");
            let colours: Vec<[f64; 3]> = lines.iter().map(|l| parse_hex(&l.0)).collect();
            for (a, ca) in colours.iter().enumerate() {
                for cb in &colours[a + 1..] {
                    assert!(
                        rgb_distance(*ca, *cb) > 40.0,
                        "{name}, {n} robots: colours {ca:?} and {cb:?} are too alike"
                    );
                }
            }
            // Robot 2 (h = 0.2) is highlighted: the one line wider than
            // the others, drawn last (on top).
            let widest = lines.iter().map(|l| l.1).fold(0.0, f64::max);
            assert_eq!(lines.iter().filter(|l| l.1 == widest).count(), 1, "{name}");
            assert_eq!(lines.last().unwrap().1, widest, "{name}: on top");
        }
    }
}

#[test]
fn many_robots_are_drawn_as_quantile_bands_not_a_line_each() {
    let tmp = tempfile::tempdir().unwrap();
    let dir = tmp.path();
    let n = 150;
    plot_still(dir, &small_spec(n, 6));
    for name in ["weights.svg", "w_minus_h.svg"] {
        let el = svg(dir, name);
        let lines = data_lines(&el);
        // Median, smallest and largest value, and robot 2 highlighted.
        assert_eq!(lines.len(), 4, "{name}: {lines:?}");
        // Two bands (5-95 %, 25-75 %) and their legend swatches are the
        // only polygons; bands span every recorded step twice.
        let bands: Vec<usize> = el
            .iter()
            .filter(|(n, _)| n == "polygon")
            .map(|(_, a)| attr(a, "points").unwrap().split_whitespace().count())
            .collect();
        assert_eq!(bands, vec![14, 14], "{name}: two bands of 2 x 7 points");
        assert!(el.len() < 400, "{name}: {} elements", el.len());
        let text = std::fs::read_to_string(dir.join(name)).unwrap();
        for label in [
            "others: median",
            "others: 5-95 %",
            "others: 25-75 %",
            "robot 2 (h = 0.20)",
        ] {
            assert!(text.contains(label), "{name}: legend has {label}");
        }
    }
}

#[test]
fn a_report_of_a_thousand_robots_caps_its_robot_table() {
    let tmp = tempfile::tempdir().unwrap();
    let dir = tmp.path();
    let n = 1000;
    let mut spec = small_spec(n, 2);
    spec.p0 = (0..n)
        .map(|i| {
            [
                0.05 + 9.9 * ((i % 40) as f64 + 0.5) / 40.0,
                0.05 + 9.9 * ((i / 40) as f64 + 0.5) / 25.0,
            ]
        })
        .collect();
    spec.h = (0..n)
        .map(|i| 0.2 + 0.8 * ((i * 37) % n) as f64 / n as f64)
        .collect();
    plot_still(dir, &spec);
    let html = std::fs::read_to_string(dir.join("report.html")).unwrap();
    let start = html.find("<h2>Robots</h2>").expect("robots table");
    let table = &html[start..start + html[start..].find("</table>").unwrap()];
    let rows = table.matches("<tr>").count() - 1; // minus the header
    assert!(rows <= trustcov_viz::MAX_ROBOT_ROWS, "{rows} rows");
    assert!(rows >= 11, "the first robots and the extremes are shown");
    // The robots with the largest and smallest final mass (found here from
    // summary.json) are among the rows, and robot 1000 too.
    let s = summary(dir);
    let mass = &s.final_state.mass;
    let argmax = (0..n).max_by(|&a, &b| mass[a].total_cmp(&mass[b])).unwrap();
    let argmin = (0..n).min_by(|&a, &b| mass[a].total_cmp(&mass[b])).unwrap();
    for i in [argmax, argmin, n - 1, 0] {
        assert!(
            table.contains(&format!("<tr><td>{}</td>", i + 1)),
            "robot {} shown",
            i + 1
        );
    }
    assert!(table.contains("not shown"), "the gaps are marked");
    // The note says where every robot is, and the figures follow soon after.
    let after = &html[start..];
    let note = &after[after.find("</table>").unwrap()..];
    assert!(note.contains("href=\"trajectory.csv\"") && note.contains("href=\"summary.json\""));
    let table_bytes = after.find("<h2>Configurations</h2>").unwrap();
    assert!(
        table_bytes < 20_000,
        "{table_bytes} bytes of table before the figures"
    );
}
