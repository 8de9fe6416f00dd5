//! `[density]` tables: TOML parsing, unknown-key rejection, validation
//! messages and building every kind.

use serde::Deserialize;
use trustcov::density::{DensitySpec, GaussianSpec};
use trustcov::{ConvexPolygon, Vec2};

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct Scenario {
    density: DensitySpec,
}

fn parse(text: &str) -> Result<DensitySpec, String> {
    toml::from_str::<Scenario>(text)
        .map(|s| s.density)
        .map_err(|e| e.to_string())
}

fn env() -> ConvexPolygon {
    ConvexPolygon::rectangle(0.0, 0.0, 15.0, 10.0).unwrap()
}

fn build_err(spec: &DensitySpec) -> String {
    match spec.build(&env(), None) {
        Ok(d) => panic!("expected an error, built {d:?}"),
        Err(e) => e.to_string(),
    }
}

#[test]
fn toml_kinds_parse() {
    assert_eq!(
        parse("[density]\nkind = \"uniform\"\n").unwrap(),
        DensitySpec::Uniform { value: 1.0 }
    );
    assert_eq!(
        parse("[density]\nkind = \"uniform\"\nvalue = 3\n").unwrap(),
        DensitySpec::Uniform { value: 3.0 }
    );
    let g = parse(
        "[density]\nkind = \"gaussian-mixture\"\nfloor = 0.01\ncomponents = [\n  { mean = [7.5, 7.5], sigma = 1.5, amplitude = 1.0 },\n  { mean = [1, 2], covariance = [[2.0, 0.5], [0.5, 1.0]] },\n]\n",
    )
    .unwrap();
    assert_eq!(
        g,
        DensitySpec::GaussianMixture {
            floor: 0.01,
            components: vec![
                GaussianSpec {
                    mean: [7.5, 7.5],
                    sigma: Some(1.5),
                    covariance: None,
                    amplitude: 1.0
                },
                GaussianSpec {
                    mean: [1.0, 2.0],
                    sigma: None,
                    covariance: Some([[2.0, 0.5], [0.5, 1.0]]),
                    amplitude: 1.0
                },
            ],
        }
    );
    let r = parse("[density]\nkind = \"raster\"\npath = \"map.png\"\nfloor = 0.1\n").unwrap();
    assert_eq!(
        r,
        DensitySpec::Raster {
            path: "map.png".into(),
            scale: 1.0,
            floor: 0.1
        }
    );
    // Round trip through TOML.
    #[derive(serde::Serialize)]
    struct Out<'a> {
        density: &'a DensitySpec,
    }
    for spec in [g, r] {
        let text = toml::to_string(&Out { density: &spec }).unwrap();
        assert_eq!(parse(&text).unwrap(), spec, "{text}");
    }
}

#[test]
fn unknown_keys_and_kinds_are_rejected() {
    let e = parse("[density]\nkind = \"uniform\"\nvalu = 2\n").unwrap_err();
    assert!(e.contains("unknown field `valu`"), "{e}");
    let e =
        parse("[density]\nkind = \"gaussian-mixture\"\nfloor = 0.1\ncomponents = []\nsigma = 1\n")
            .unwrap_err();
    assert!(e.contains("unknown field `sigma`"), "{e}");
    let e = parse("[density]\nkind = \"raster\"\npath = \"a.csv\"\nscal = 2\n").unwrap_err();
    assert!(e.contains("unknown field `scal`"), "{e}");
    let e = parse("[density]\nkind = \"gaussian-mixture\"\nfloor = 0.1\ncomponents = [{ mean = [0, 0], sigma = 1, amp = 2 }]\n").unwrap_err();
    assert!(e.contains("unknown field `amp`"), "{e}");
    let e = parse("[density]\nkind = \"gaussian\"\n").unwrap_err();
    assert!(e.contains("unknown variant `gaussian`"), "{e}");
    let e = parse("[density]\nvalue = 1\n").unwrap_err();
    assert!(e.contains("kind"), "{e}");
}

fn mixture(floor: f64, components: Vec<GaussianSpec>) -> DensitySpec {
    DensitySpec::GaussianMixture { floor, components }
}

fn iso(sigma: f64) -> GaussianSpec {
    GaussianSpec {
        mean: [1.0, 1.0],
        sigma: Some(sigma),
        covariance: None,
        amplitude: 1.0,
    }
}

#[test]
fn validation_names_the_field() {
    assert_eq!(
        build_err(&DensitySpec::Uniform { value: 0.0 }),
        "density.value: must be positive and finite, got 0"
    );
    assert!(build_err(&DensitySpec::Uniform { value: f64::NAN }).starts_with("density.value:"));
    assert_eq!(
        build_err(&mixture(0.0, vec![])),
        "density.floor: must be positive and finite, got 0"
    );
    assert_eq!(
        build_err(&mixture(0.1, vec![iso(1.0), iso(-1.0)])),
        "density.components[1].sigma: must be positive, got -1"
    );
    let mut c = iso(1.0);
    c.amplitude = -2.0;
    assert_eq!(
        build_err(&mixture(0.1, vec![c])),
        "density.components[0].amplitude: must be non-negative and finite, got -2"
    );
    let mut c = iso(1.0);
    c.sigma = None;
    c.covariance = Some([[1.0, 2.0], [2.0, 1.0]]);
    let e = build_err(&mixture(0.1, vec![iso(1.0), iso(1.0), c.clone()]));
    assert!(
        e.starts_with("density.components[2].covariance: not positive definite"),
        "{e}"
    );
    c.covariance = Some([[1.0, 0.2], [0.3, 1.0]]);
    assert!(build_err(&mixture(0.1, vec![c.clone()])).contains("not symmetric"));
    c.sigma = Some(1.0);
    assert!(build_err(&mixture(0.1, vec![c.clone()])).contains("not both"));
    c.sigma = None;
    c.covariance = None;
    assert!(build_err(&mixture(0.1, vec![c])).starts_with("density.components[0]: missing sigma"));
    let mut c = iso(1.0);
    c.mean = [f64::INFINITY, 0.0];
    assert!(build_err(&mixture(0.1, vec![c])).starts_with("density.components[0].mean"));
    let raster = |scale: f64, floor: f64| DensitySpec::Raster {
        path: "x.csv".into(),
        scale,
        floor,
    };
    assert!(build_err(&raster(-1.0, 0.0)).starts_with("density.scale: must be non-negative"));
    assert!(build_err(&raster(1.0, -0.5)).starts_with("density.floor: must be non-negative"));
    assert!(build_err(&raster(1.0, 0.0)).contains("cannot read x.csv"));
}

#[test]
fn builds_every_kind_and_resolves_raster_paths() {
    let u = DensitySpec::Uniform { value: 2.0 }
        .build(&env(), None)
        .unwrap();
    assert_eq!(u.value(Vec2::new(1.0, 1.0)), 2.0);
    let g = mixture(0.1, vec![iso(1.0)]).build(&env(), None).unwrap();
    assert!((g.value(Vec2::new(1.0, 1.0)) - 1.1).abs() < 1e-15);

    let dir = tempfile::tempdir().unwrap();
    std::fs::create_dir(dir.path().join("maps")).unwrap();
    // 3 columns x 2 rows; the first line is the top row (y in [5, 10]).
    std::fs::write(dir.path().join("maps/m.csv"), "1,2,3\n4,5,6\n").unwrap();
    let spec = DensitySpec::Raster {
        path: "maps/m.csv".into(),
        scale: 2.0,
        floor: 0.5,
    };
    let r = spec.build(&env(), Some(dir.path())).unwrap();
    assert_eq!(r.value(Vec2::new(1.0, 9.0)), 2.5);
    assert_eq!(r.value(Vec2::new(14.0, 1.0)), 12.5);
    let total = r.moments(env().vertices(), Vec2::ZERO).mass;
    assert!((total - 25.0 * (2.0 * 21.0 + 6.0 * 0.5)).abs() < 1e-10);
    // An absolute path ignores base_dir.
    let abs = DensitySpec::Raster {
        path: dir.path().join("maps/m.csv"),
        scale: 1.0,
        floor: 0.0,
    };
    assert!(abs
        .build(&env(), Some(std::path::Path::new("/nonexistent")))
        .is_ok());
    // Zero everywhere is rejected.
    std::fs::write(dir.path().join("zero.csv"), "0,0\n0,0\n").unwrap();
    let zero = DensitySpec::Raster {
        path: "zero.csv".into(),
        scale: 1.0,
        floor: 0.0,
    };
    let e = zero
        .build(&env(), Some(dir.path()))
        .unwrap_err()
        .to_string();
    assert!(e.contains("zero everywhere"), "{e}");
    // File errors name the file and line.
    std::fs::write(dir.path().join("neg.csv"), "1,2\n3,-4\n").unwrap();
    let neg = DensitySpec::Raster {
        path: "neg.csv".into(),
        scale: 1.0,
        floor: 0.0,
    };
    let e = neg.build(&env(), Some(dir.path())).unwrap_err().to_string();
    assert!(
        e.contains("neg.csv") && e.contains("line 2, column 2: value -4 is negative"),
        "{e}"
    );
}
