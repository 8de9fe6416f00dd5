//! Every check of a scenario's values; errors name the field and, when the
//! text is known, the line where it is written.

use super::error::ScenarioError;
use super::limits::{self, fmt_num};
use super::lines::find_line;
use super::placement::{self, Positions};
use super::prepare::{Loaded, LoadedCsv, LoadedDensity};
use super::schema::Scenario;
use super::values::{self, Values};
use crate::density::{Density, DensityError, DensitySpec};
use crate::geometry::{ConvexPolygon, Vec2};
use crate::model::TrustLaw;
use crate::simulation::engine::Method;
use std::sync::Arc;

/// A scenario that passed every check, with everything built on the way.
pub(super) struct Checked {
    pub environment: ConvexPolygon,
    pub density: Arc<dyn Density>,
    pub positions: Vec<Vec2>,
    pub w0: Vec<f64>,
    pub h: Vec<f64>,
    /// The files read (or reused), to keep in the scenario.
    pub loaded: Loaded,
}

/// What a number must be, besides finite.
#[derive(Clone, Copy)]
enum Lower {
    Positive,
    NonNegative,
    Any,
}

/// Where errors point: the origin (file or built-in name) and its text.
struct Ctx<'a> {
    origin: &'a str,
    source: Option<&'a str>,
}

impl Ctx<'_> {
    fn line(&self, table: &str, key: &str) -> Option<usize> {
        self.source.and_then(|s| find_line(s, table, key))
    }

    fn invalid(&self, table: &str, key: &str, message: impl Into<String>) -> ScenarioError {
        let field = if table.is_empty() {
            key.to_string()
        } else {
            format!("{table}.{key}")
        };
        ScenarioError::Invalid {
            origin: self.origin.to_string(),
            line: self.line(table, key),
            field,
            message: message.into(),
        }
    }

    /// The one number check: finite, `lower`, and `|x| <= max`.
    fn number(
        &self,
        table: &str,
        key: &str,
        x: f64,
        lower: Lower,
        max: f64,
    ) -> Result<(), ScenarioError> {
        match number_problem(x, lower, max) {
            Some(m) => Err(self.invalid(table, key, m)),
            None => Ok(()),
        }
    }

    fn point(&self, table: &str, key: &str, what: &str, p: [f64; 2]) -> Result<(), ScenarioError> {
        match point_problem(what, p) {
            Some(m) => Err(self.invalid(table, key, m)),
            None => Ok(()),
        }
    }
}

/// What is wrong with `x` (finite, `lower`, `|x| <= max`), if anything.
fn number_problem(x: f64, lower: Lower, max: f64) -> Option<String> {
    if !x.is_finite() {
        return Some(format!("must be finite, got {}", fmt_num(x)));
    }
    match lower {
        Lower::Positive if x <= 0.0 => Some(format!("must be positive, got {}", fmt_num(x))),
        Lower::NonNegative if x < 0.0 => Some(format!("must be non-negative, got {}", fmt_num(x))),
        Lower::Any if x.abs() > max => Some(format!(
            "must be between {} and {}, got {}",
            fmt_num(-max),
            fmt_num(max),
            fmt_num(x)
        )),
        _ if x > max => Some(format!(
            "must be at most {}, got {}",
            fmt_num(max),
            fmt_num(x)
        )),
        _ => None,
    }
}

/// What is wrong with a point's coordinates, if anything.
fn point_problem(what: &str, p: [f64; 2]) -> Option<String> {
    let max = limits::MAX_COORDINATE;
    if p.iter().all(|c| c.is_finite() && c.abs() <= max) {
        return None;
    }
    Some(format!(
        "{what} [{}, {}] must have finite coordinates between {} and {}",
        fmt_num(p[0]),
        fmt_num(p[1]),
        fmt_num(-max),
        fmt_num(max)
    ))
}

/// `name` must be a plain file name: it names the output folder.
pub fn plain_file_name(name: &str) -> Result<(), String> {
    if name.trim().is_empty() {
        return Err("must not be empty".into());
    }
    if name == "." || name == ".." || name.contains("..") {
        return Err(format!(
            "must be a plain file name, not `{}`",
            name.escape_debug()
        ));
    }
    if let Some(c) = name
        .chars()
        .find(|c| matches!(c, '/' | '\\' | ':') || c.is_control())
    {
        return Err(format!(
            "must be a plain file name (it names the output folder): `{}` holds {:?}",
            name.escape_debug(),
            c
        ));
    }
    if name.trim() != name {
        return Err(format!(
            "must not start or end with spaces: `{}`",
            name.escape_debug()
        ));
    }
    if name.len() > 200 {
        return Err(format!("is {} bytes long; at most 200", name.len()));
    }
    Ok(())
}

/// Checks every value of `s`, reusing the files `s` has read; `origin` and
/// `source` locate errors.
pub(super) fn check(
    s: &Scenario,
    origin: &str,
    source: Option<&str>,
) -> Result<Checked, ScenarioError> {
    let ctx = Ctx { origin, source };
    plain_file_name(&s.name).map_err(|m| ctx.invalid("", "name", m))?;
    if s.seed > i64::MAX as u64 {
        return Err(ctx.invalid("", "seed", format!("must be at most {}", i64::MAX)));
    }
    let environment = environment(&ctx, s)?;
    control_and_integration(&ctx, s)?;
    if source.is_some() {
        parameters_of_other_laws(&ctx, s)?;
    }
    let mut loaded = Loaded::default();
    let density = density(&ctx, s, &environment, &mut loaded)?;
    let (w0, h) = robot_values(&ctx, s)?;
    super::sensor_spec::check(s, &h, origin, source)?;
    let positions = positions(&ctx, s, &environment, &mut loaded)?;
    Ok(Checked {
        environment,
        density,
        positions,
        w0,
        h,
        loaded,
    })
}

fn environment(ctx: &Ctx, s: &Scenario) -> Result<ConvexPolygon, ScenarioError> {
    let e = &s.environment;
    let key = if e.polygon.is_some() && e.bbox.is_none() {
        "polygon"
    } else {
        "box"
    };
    if let Some(b) = e.bbox {
        ctx.point("environment", "box", "corner", [b[0], b[1]])?;
        ctx.point("environment", "box", "corner", [b[2], b[3]])?;
    }
    for &v in e.polygon.iter().flatten() {
        ctx.point("environment", "polygon", "vertex", v)?;
    }
    let q = s
        .environment_polygon()
        .map_err(|(key, m)| ctx.invalid("environment", key, m))?;
    let d = q.diameter();
    let (lo, hi) = q.bounding_box();
    let far = [lo.x, lo.y, hi.x, hi.y]
        .iter()
        .fold(0.0f64, |m, c| m.max(c.abs()));
    if d < limits::MIN_DIAMETER {
        return Err(ctx.invalid(
            "environment",
            key,
            format!(
                "is {} across; Q must be at least {} across",
                fmt_num(d),
                fmt_num(limits::MIN_DIAMETER)
            ),
        ));
    }
    if far > 1.0 && d < limits::MIN_RELATIVE_DIAMETER * far {
        return Err(ctx.invalid(
            "environment",
            key,
            format!(
                "is {} across at {} from the origin; Q must be at least {} of its distance from the origin across (move it closer to the origin)",
                fmt_num(d),
                fmt_num(far),
                fmt_num(limits::MIN_RELATIVE_DIAMETER)
            ),
        ));
    }
    if let Some(reason) = crate::geometry::thin_environment(&q) {
        return Err(ctx.invalid("environment", key, format!("is too thin: {reason}")));
    }
    Ok(q)
}

fn control_and_integration(ctx: &Ctx, s: &Scenario) -> Result<(), ScenarioError> {
    use Lower::*;
    let c = &s.control;
    ctx.number("control", "k_p", c.k_p, Positive, f64::MAX)?;
    ctx.number("control", "k_w", c.k_w, NonNegative, f64::MAX)?;
    ctx.number("control", "alpha", c.alpha, Positive, f64::MAX)?;
    if let Some(v) = c.max_speed {
        ctx.number("control", "max_speed", v, Positive, f64::MAX)?;
    }
    if !(c.momentum >= 0.0 && c.momentum < 1.0) {
        return Err(ctx.invalid(
            "control",
            "momentum",
            format!(
                "is {}: the heavy-ball momentum must satisfy 0 <= momentum < 1 \
                 (0 is the point law; at 1 the flow never decays)",
                fmt_num(c.momentum)
            ),
        ));
    }
    let i = &s.integration;
    if c.law == TrustLaw::HeavyBall && i.method != Method::Euler {
        return Err(ctx.invalid(
            "integration",
            "method",
            format!(
                "is `{}`: law = \"heavy-ball\" carries its momentum from one Euler step to \
                 the next and runs only with method = \"euler\"",
                i.method.name()
            ),
        ));
    }
    for (key, x) in [
        ("dt", i.dt),
        ("t_end", i.t_end),
        ("record_interval", i.record_interval),
        ("tolerance", i.tolerance),
    ] {
        ctx.number("integration", key, x, Positive, f64::MAX)?;
    }
    if c.k_p * i.dt > 1.0 {
        return Err(ctx.invalid(
            "integration",
            "dt",
            format!(
                "is too large: k_p * dt = {} must be at most 1 (so that each step stays inside Q)",
                fmt_num(c.k_p * i.dt)
            ),
        ));
    }
    let steps = i.t_end / i.dt;
    if steps > limits::MAX_STEPS {
        return Err(ctx.invalid(
            "integration",
            "t_end",
            format!(
                "= {} with dt = {} gives {} steps; at most {} (shorten t_end or take a larger dt)",
                fmt_num(i.t_end),
                fmt_num(i.dt),
                fmt_num(steps.ceil()),
                fmt_num(limits::MAX_STEPS)
            ),
        ));
    }
    Ok(())
}

/// A file that sets a parameter its own law never reads (`momentum` without
/// `law = "heavy-ball"`, `resilient_f` without `law = "resilient"`) is refused:
/// the value would be silently ignored. Only files are checked, since a law
/// chosen later (`--law`, `compare`, a sweep's `law`) may legitimately leave
/// the file's parameters unused.
fn parameters_of_other_laws(ctx: &Ctx, s: &Scenario) -> Result<(), ScenarioError> {
    let c = &s.control;
    let default = super::schema::ControlSpec::default();
    let unused = [
        (
            "momentum",
            TrustLaw::HeavyBall,
            c.momentum != default.momentum,
            fmt_num(c.momentum),
        ),
        (
            "resilient_f",
            TrustLaw::Resilient,
            c.resilient_f != default.resilient_f,
            c.resilient_f.to_string(),
        ),
    ];
    for (key, owner, changed, value) in unused {
        if c.law != owner && changed {
            return Err(ctx.invalid(
                "control",
                key,
                format!(
                    "is {value}, but only law = \"{}\" uses it and this scenario's law is \"{}\" \
                     (remove `{key}` or set law = \"{}\")",
                    owner.name(),
                    c.law.name(),
                    owner.name()
                ),
            ));
        }
    }
    Ok(())
}

/// The range checks of `[density]` that the density itself does not make
/// (its own checks come after: positivity, covariances, files).
fn density_ranges(ctx: &Ctx, spec: &DensitySpec) -> Result<(), ScenarioError> {
    use Lower::*;
    let max = limits::MAX_DENSITY;
    match spec {
        DensitySpec::Uniform { value } => ctx.number("density", "value", *value, Positive, max),
        DensitySpec::GaussianMixture { floor, components } => {
            ctx.number("density", "floor", *floor, Positive, max)?;
            for (k, g) in components.iter().enumerate() {
                let table = format!("density.components[{k}]");
                let fail = |key: &str, problem: Option<String>| match problem {
                    None => Ok(()),
                    Some(message) => Err(ScenarioError::Invalid {
                        origin: ctx.origin.to_string(),
                        line: ctx
                            .line(&table, key)
                            .or_else(|| ctx.line("density", "components")),
                        field: format!("{table}.{key}"),
                        message,
                    }),
                };
                fail("mean", point_problem("mean", g.mean))?;
                if let Some(sigma) = g.sigma {
                    fail(
                        "sigma",
                        number_problem(sigma, Positive, limits::MAX_COORDINATE),
                    )?;
                }
                for x in g.covariance.iter().flatten().flatten() {
                    fail(
                        "covariance",
                        number_problem(*x, Any, limits::MAX_COORDINATE.powi(2)),
                    )?;
                }
                fail("amplitude", number_problem(g.amplitude, NonNegative, max))?;
            }
            Ok(())
        }
        DensitySpec::Raster { scale, floor, .. } => {
            ctx.number("density", "scale", *scale, NonNegative, max)?;
            ctx.number("density", "floor", *floor, NonNegative, max)
        }
    }
}

fn density(
    ctx: &Ctx,
    s: &Scenario,
    q: &ConvexPolygon,
    loaded: &mut Loaded,
) -> Result<Arc<dyn Density>, ScenarioError> {
    density_ranges(ctx, &s.density)?;
    let density = match s.loaded.density(&s.environment, &s.density) {
        Some(d) => d,
        None => s
            .density
            .build(q, None)
            .map_err(|e| density_error(ctx, e))?,
    };
    loaded.density = Some(Arc::new(LoadedDensity {
        environment: s.environment.clone(),
        spec: s.density.clone(),
        density: density.clone(),
    }));
    // Masses and costs are sums of phi over Q: keep its mean in range.
    let v = q.vertices();
    let mass = density.moments(v, v[0]).mass;
    let mean = mass / q.area();
    let bad = if !mean.is_finite() || mean > limits::MAX_DENSITY {
        Some(format!("at most {}", fmt_num(limits::MAX_DENSITY)))
    } else if mean < limits::MIN_DENSITY {
        Some(format!("at least {}", fmt_num(limits::MIN_DENSITY)))
    } else {
        None
    };
    if let Some(bound) = bad {
        return Err(ctx.invalid(
            "density",
            "kind",
            format!(
                "gives a mean density over Q of {}; it must be {bound} (rescale the density; its scale matters: \
                 the trust laws move w at k_w / mass (eqs. 9 and 14), so scale k_w by the same factor to keep the weights' rate)",
                fmt_num(mean)
            ),
        ));
    }
    Ok(density)
}

fn density_error(ctx: &Ctx, e: DensityError) -> ScenarioError {
    let (field, line) = match &e {
        DensityError::Field { field, .. } => {
            // `density.components[1].sigma`: at its `[[density.components]]`
            // table, or else on the line of `components`; `density.value` on
            // the line of `value`.
            let rest = field.strip_prefix("density.").unwrap_or("kind");
            let key = rest.split(['.', '[']).next().unwrap_or("kind");
            let own = rest
                .strip_prefix("components[")
                .and_then(|r| r.split_once(']'))
                .and_then(|(k, sub)| {
                    ctx.line(
                        &format!("density.components[{k}]"),
                        sub.trim_start_matches('.'),
                    )
                });
            let line = own
                .or_else(|| ctx.line("density", key))
                .or_else(|| ctx.line("density", "kind"));
            (field.clone(), line)
        }
        _ => ("density.path".to_string(), ctx.line("density", "path")),
    };
    ScenarioError::Density {
        origin: ctx.origin.to_string(),
        line,
        field,
        source: Box::new(e),
    }
}

fn robot_values(ctx: &Ctx, s: &Scenario) -> Result<(Vec<f64>, Vec<f64>), ScenarioError> {
    let r = &s.robots;
    if r.n == 0 {
        return Err(ctx.invalid("robots", "n", "must be at least 1, got 0"));
    }
    if r.n > limits::MAX_ROBOTS {
        return Err(ctx.invalid(
            "robots",
            "n",
            format!("must be at most {}, got {}", limits::MAX_ROBOTS, r.n),
        ));
    }
    let mut out = Vec::new();
    for (key, v, stream) in [
        ("w0", &r.w0, values::STREAM_W0),
        ("h", &r.h, values::STREAM_H),
    ] {
        match v {
            Values::Each(list) if list.len() != r.n => {
                return Err(ctx.invalid(
                    "robots",
                    key,
                    format!(
                        "has {} values, expected n = {} (or give one value for all)",
                        list.len(),
                        r.n
                    ),
                ))
            }
            Values::Drawn(d) => d.check().map_err(|m| ctx.invalid("robots", key, m))?,
            _ => {}
        }
        let resolved = v.resolve(r.n, s.seed, stream);
        if let Some(k) = resolved.iter().position(|x| !in_weight_range(*x)) {
            return Err(ctx.invalid(
                "robots",
                key,
                format!(
                    "value {k} is {}; values must be finite, between {} and {}",
                    fmt_num(resolved[k]),
                    fmt_num(-limits::MAX_WEIGHT),
                    fmt_num(limits::MAX_WEIGHT)
                ),
            ));
        }
        out.push(resolved);
    }
    let (mut h, mut w0) = (out.pop().unwrap_or_default(), out.pop().unwrap_or_default());
    for (k, set) in r.set.iter().enumerate() {
        let table = format!("robots.set[{k}]");
        let indices = set
            .indices(r.n)
            .map_err(|(key, m)| ctx.invalid(&table, key, m))?;
        if set.w0.is_none() && set.h.is_none() {
            return Err(ScenarioError::Invalid {
                origin: ctx.origin.to_string(),
                line: ctx.line(&table, ""),
                field: table,
                message: "sets nothing: give `w0` and/or `h`".into(),
            });
        }
        for (key, value, target) in [("w0", set.w0, &mut w0), ("h", set.h, &mut h)] {
            if let Some(x) = value {
                ctx.number(&table, key, x, Lower::Any, limits::MAX_WEIGHT)?;
                for &i in &indices {
                    target[i] = x;
                }
            }
        }
    }
    Ok((w0, h))
}

fn in_weight_range(x: f64) -> bool {
    x.is_finite() && x.abs() <= limits::MAX_WEIGHT
}

fn positions(
    ctx: &Ctx,
    s: &Scenario,
    q: &ConvexPolygon,
    loaded: &mut Loaded,
) -> Result<Vec<Vec2>, ScenarioError> {
    let n = s.robots.n;
    let at = |m: String| ctx.invalid("robots", "positions", m);
    let inside = |points: &[Vec2], what: &dyn Fn(usize) -> String| {
        for (k, p) in points.iter().enumerate() {
            ctx.point("robots", "positions", &what(k), [p.x, p.y])?;
            if !q.contains(*p) {
                return Err(at(format!(
                    "{} = [{}, {}] is outside the environment Q",
                    what(k),
                    fmt_num(p.x),
                    fmt_num(p.y)
                )));
            }
        }
        Ok(())
    };
    let count = |found: usize| {
        if found == n {
            Ok(())
        } else {
            Err(at(format!("has {found} positions, expected n = {n}")))
        }
    };
    let mut rng = values::stream_rng(s.seed, values::STREAM_POSITIONS);
    match &s.robots.positions {
        Positions::Random => Ok(placement::numbered(
            placement::uniform_in(q, n, &mut rng).points,
        )),
        Positions::Explicit(ps) => {
            count(ps.len())?;
            let points: Vec<Vec2> = ps.iter().map(|&p| Vec2::from(p)).collect();
            inside(&points, &|k| format!("position {k}"))?;
            Ok(points)
        }
        Positions::Grid(g) => {
            let [nx, ny] = match g {
                Some(g) => *g,
                None => placement::auto_grid(q, n).ok_or_else(|| {
                    at(format!("\"grid\": Q is too thin for an even grid of {n} robots; give `{{ grid = [nx, ny] }}`, explicit positions or \"random\""))
                })?,
            };
            if nx == 0 || ny == 0 || nx.saturating_mul(ny) > 64 * limits::MAX_ROBOTS {
                return Err(at(format!(
                    "grid = [{nx}, {ny}]: nx and ny must be at least 1 and nx * ny at most {}",
                    64 * limits::MAX_ROBOTS
                )));
            }
            let mut points = placement::grid_centres(q, nx, ny);
            if points.len() < n {
                return Err(at(format!(
                    "grid = [{nx}, {ny}] has {} cell centres inside Q, fewer than n = {n}",
                    points.len()
                )));
            }
            points.truncate(n);
            Ok(points)
        }
        Positions::Cluster { center, sigma } => {
            ctx.point("robots", "positions", "cluster centre", *center)?;
            let c = Vec2::from(*center);
            if !q.contains(c) {
                return Err(at(format!(
                    "cluster centre [{}, {}] is outside the environment Q",
                    fmt_num(c.x),
                    fmt_num(c.y)
                )));
            }
            ctx.number(
                "robots",
                "positions",
                *sigma,
                Lower::Positive,
                limits::MAX_COORDINATE,
            )
            .map_err(|e| match e {
                ScenarioError::Invalid {
                    origin,
                    line,
                    field,
                    message,
                } => ScenarioError::Invalid {
                    origin,
                    line,
                    field,
                    message: format!("cluster sigma {message}"),
                },
                other => other,
            })?;
            placement::cluster(q, n, c, *sigma, &mut rng)
                .map(|sample| placement::numbered(sample.points))
                .ok_or_else(|| {
                    at(format!(
                        "cluster: fewer than 1 in {} draws fall inside Q; take a smaller sigma (now {})",
                        placement::CLUSTER_MAX_DRAWS_PER_ROBOT,
                        fmt_num(*sigma)
                    ))
                })
        }
        Positions::Csv(path) => {
            let csv = match s.loaded.csv(path) {
                Some(c) => c,
                None => Arc::new(read_csv(ctx, path)?),
            };
            loaded.csv = Some(csv.clone());
            count(csv.points.len())?;
            inside(&csv.points, &|k| {
                format!("{} line {}: position", path.display(), csv.lines[k])
            })?;
            Ok(csv.points.clone())
        }
    }
}

fn read_csv(ctx: &Ctx, path: &std::path::Path) -> Result<LoadedCsv, ScenarioError> {
    let text = crate::io::read_data_text(path).map_err(|source| ScenarioError::Io {
        path: path.display().to_string(),
        source,
    })?;
    let header: Vec<&str> = text
        .lines()
        .map(str::trim)
        .find(|l| !l.is_empty())
        .unwrap_or("")
        .split(',')
        .map(str::trim)
        .collect();
    if header != ["x", "y"] {
        return Err(ctx.invalid(
            "robots",
            "positions",
            format!(
                "{}: the header must be `x,y`, got `{}`",
                path.display(),
                header.join(",")
            ),
        ));
    }
    let (sites, lines) = crate::io::parse_sites_csv_with_lines(&text).map_err(|source| {
        ScenarioError::PositionsCsv {
            origin: ctx.origin.to_string(),
            line: ctx.line("robots", "positions"),
            path: path.display().to_string(),
            source: Box::new(source),
        }
    })?;
    Ok(LoadedCsv {
        path: path.to_path_buf(),
        points: sites.iter().map(|s| s.position).collect(),
        lines,
    })
}
