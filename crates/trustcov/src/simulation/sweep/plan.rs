//! The runs a sweep stands for, in a fixed order: the grid's combinations
//! (keys alphabetical, the first slowest), each crossed with every
//! `[[case]]` (in file order; a case's values override the grid's), each
//! with every seed. Run `k` is configuration `k / seeds` with seed number
//! `k % seeds`; its id is `k` with six digits.

use super::spec::{value_text, LoadedSpec};
use super::SweepError;
use crate::model::TrustLaw;
use crate::simulation::adversary::AdversaryKind;
use crate::simulation::adversary::AdversarySpec;
use crate::simulation::scenario::sensor_spec::{DriftSpec, SensorKind, SensorSpec, StepSpec};
use crate::simulation::scenario::{Overrides, Scenario, ScenarioError};
use std::collections::{BTreeMap, HashMap};

/// One configuration: parameter name -> value as written (`"point"`, `0.05`).
pub type Config = BTreeMap<String, String>;

/// One run of the plan.
#[derive(Clone, Debug, PartialEq)]
pub struct PlannedRun {
    /// Position in the plan (0-based).
    pub index: usize,
    /// The configuration's parameters.
    pub config: Config,
    /// The seed.
    pub seed: u64,
}

impl PlannedRun {
    /// The run's id (its run file is `runs/<id>.json`).
    pub fn id(&self) -> String {
        format!("{:06}", self.index)
    }
}

/// Every run of a spec, and the swept parameters (the CSV's columns). The
/// runs are not listed: run `k` is made from its configuration and seed on
/// demand ([`Plan::run`]), so a plan's memory grows with its
/// configurations and seeds, not with their product.
#[derive(Clone, Debug)]
pub struct Plan {
    /// The spec.
    pub spec: LoadedSpec,
    /// The parameters that vary or are set, in column order.
    pub columns: Vec<String>,
    /// The configurations (the `[set]` values included), in plan order.
    pub configs: Vec<Config>,
    /// The seeds of every configuration, in order.
    pub seeds: Vec<u64>,
}

impl Plan {
    /// Expands `spec` and checks that every configuration makes a valid
    /// scenario (errors name the spec's line).
    pub fn new(spec: LoadedSpec) -> Result<Plan, SweepError> {
        let plan = Plan::expand(spec)?;
        for index in (0..plan.len()).step_by(plan.seeds.len()) {
            plan.scenario(&plan.run(index))?;
        }
        Ok(plan)
    }

    /// Expands `spec` into its configurations and seeds without loading any
    /// scenario (what `sweep merge` needs to check run files); refuses two
    /// configurations that are the same (a `[[case]]` overriding every value
    /// of a `[grid]` list).
    pub fn expand(spec: LoadedSpec) -> Result<Plan, SweepError> {
        let s = &spec.spec;
        let mut configs: Vec<Config> = vec![Config::new()];
        for (k, values) in &s.grid {
            configs = configs
                .into_iter()
                .flat_map(|c| {
                    values.iter().map(move |v| {
                        let mut c = c.clone();
                        c.insert(k.clone(), value_text(v));
                        c
                    })
                })
                .collect();
        }
        if !s.case.is_empty() {
            configs = configs
                .into_iter()
                .flat_map(|c| {
                    s.case.iter().map(move |case| {
                        let mut c = c.clone();
                        c.extend(case.iter().map(|(k, v)| (k.clone(), value_text(v))));
                        c
                    })
                })
                .collect();
        }
        let mut columns: Vec<String> = s.set.keys().cloned().collect();
        for c in &configs {
            for k in c.keys() {
                if !columns.contains(k) {
                    columns.push(k.clone());
                }
            }
        }
        columns.sort_by_key(|k| super::spec::PARAMETERS.iter().position(|p| p == k));
        let set: Config = s
            .set
            .iter()
            .map(|(k, v)| (k.clone(), value_text(v)))
            .collect();
        let configs: Vec<Config> = configs
            .into_iter()
            .map(|c| {
                let mut full = set.clone();
                full.extend(c);
                full
            })
            .collect();
        refuse_same_configurations(&spec, &configs)?;
        let seeds = s.seeds.list();
        Ok(Plan {
            spec,
            columns,
            configs,
            seeds,
        })
    }

    /// Number of runs (configurations x seeds).
    pub fn len(&self) -> usize {
        self.configs.len() * self.seeds.len()
    }

    /// Whether the plan has no runs (never, for a parsed spec).
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }

    /// Run `index` (below [`Plan::len`]).
    pub fn run(&self, index: usize) -> PlannedRun {
        let n = self.seeds.len();
        PlannedRun {
            index,
            config: self.configs[index / n].clone(),
            seed: self.seeds[index % n],
        }
    }

    /// Every run, in index order.
    pub fn runs(&self) -> impl Iterator<Item = PlannedRun> + '_ {
        (0..self.len()).map(|i| self.run(i))
    }

    /// The scenario of a run: the base (or `scenario`), the parameters and
    /// the seed applied, validated.
    pub fn scenario(&self, run: &PlannedRun) -> Result<Scenario, SweepError> {
        let spec = &self.spec;
        let err = |key: &str, message: String| SweepError::Input {
            origin: spec.origin.clone(),
            line: spec
                .line("grid", key)
                .or_else(|| spec.line("set", key))
                .or_else(|| {
                    (0..spec.spec.case.len()).find_map(|i| spec.line(&format!("case[{i}]"), key))
                }),
            message: format!("`{key}` {message}"),
        };
        let base = run.config.get("scenario").unwrap_or(&spec.spec.base);
        let mut s = if Scenario::builtin_toml(base).is_some() {
            Scenario::builtin(base)
        } else {
            Scenario::load(&spec.base_dir.join(base).display().to_string())
        }
        .map_err(|e| {
            err(
                if run.config.contains_key("scenario") {
                    "scenario"
                } else {
                    "base"
                },
                e.to_string(),
            )
        })?;
        let number = |key: &str, v: &str| -> Result<f64, SweepError> {
            v.parse::<f64>()
                .map_err(|_| err(key, format!("must be a number, got `{v}`")))
        };
        for (k, v) in &run.config {
            match k.as_str() {
                "scenario" => {}
                "law" => {
                    s.control.law = v.parse().map_err(|e| err(k, format!("{e}")))?;
                }
                "t_end" => s.integration.t_end = number(k, v)?,
                "momentum" => s.control.momentum = number(k, v)?,
                "resilient_f" => {
                    s.control.resilient_f = v
                        .parse()
                        .map_err(|_| err(k, format!("must be a whole number, got `{v}`")))?
                }
                "sigma" => {
                    s.sensor = Some(SensorSpec {
                        model: SensorKind::Noisy,
                        sigma: Some(number(k, v)?),
                        ..SensorSpec::default()
                    })
                }
                "sensor" => {
                    s.sensor = Some(sensor_preset(v).ok_or_else(|| {
                        err(
                            k,
                            format!("`{v}` is not quadratic, noisy:SIGMA, power:EXPONENT or drift"),
                        )
                    })?)
                }
                "adversary" => {
                    s.adversary = adversary_preset(v).ok_or_else(|| {
                        err(
                            k,
                            format!("`{v}` is not none, inflate, constant or weight-grab"),
                        )
                    })?
                }
                _ => return Err(err(k, "is not a sweep parameter".into())),
            }
        }
        // A swept parameter that this configuration's law never reads would
        // give runs that differ in name only.
        for (key, owner) in [
            ("momentum", TrustLaw::HeavyBall),
            ("resilient_f", TrustLaw::Resilient),
        ] {
            if run.config.contains_key(key) && s.control.law != owner {
                return Err(err(
                    key,
                    format!(
                        "is swept, but only law = \"{}\" uses it and this configuration's law is \"{}\"",
                        owner.name(),
                        s.control.law.name()
                    ),
                ));
            }
        }
        s.seed = run.seed;
        s.apply_overrides(&Overrides::default()).map_err(|e| {
            // point at the swept parameter that made the scenario invalid
            let key = match &e {
                ScenarioError::Invalid { field, .. } => {
                    let last = field.rsplit('.').next().unwrap_or_default();
                    let first = field.split(['.', '[']).next().unwrap_or_default();
                    let first = if first == "sensor" && run.config.contains_key("sigma") {
                        "sigma"
                    } else {
                        first
                    };
                    [last, first]
                        .into_iter()
                        .find(|k| run.config.contains_key(*k))
                        .unwrap_or("base")
                        .to_string()
                }
                _ => "base".to_string(),
            };
            err(&key, format!("gives an invalid scenario: {e}"))
        })?;
        Ok(s)
    }
}

/// Refuses two equal configurations, naming a `[[case]]` key that
/// overrides a `[grid]` list (the only way the lists, each free of repeats,
/// can give the same configuration twice).
fn refuse_same_configurations(spec: &LoadedSpec, configs: &[Config]) -> Result<(), SweepError> {
    let mut seen: HashMap<&Config, usize> = HashMap::new();
    for (i, c) in configs.iter().enumerate() {
        let Some(&j) = seen.get(c) else {
            seen.insert(c, i);
            continue;
        };
        let s = &spec.spec;
        let overriding = s.case.iter().enumerate().find_map(|(ci, case)| {
            case.keys()
                .find(|k| s.grid.contains_key(*k))
                .map(|k| (ci, k.clone()))
        });
        let (line, why) = match &overriding {
            Some((ci, k)) => (
                spec.line(&format!("case[{ci}]"), k),
                format!(": `case[{ci}].{k}` overrides every value of `grid.{k}`"),
            ),
            None => (None, String::new()),
        };
        let text = c
            .iter()
            .map(|(k, v)| format!("{k}={v}"))
            .collect::<Vec<_>>()
            .join(" ");
        return Err(SweepError::Input {
            origin: spec.origin.clone(),
            line,
            message: format!(
                "configurations {} and {} are the same ({text}){why}; each configuration may appear once, or its runs would be counted as separate samples",
                j + 1,
                i + 1
            ),
        });
    }
    Ok(())
}

/// The sensor presets: `quadratic`, `noisy:SIGMA`, `power:EXPONENT`, and
/// `drift` (robot 0's health steps to 0.4 at t = 20 s).
pub fn sensor_preset(v: &str) -> Option<SensorSpec> {
    let (name, arg) = v.split_once(':').map_or((v, None), |(a, b)| (a, Some(b)));
    let num = || arg.and_then(|a| a.parse::<f64>().ok());
    Some(match name {
        "quadratic" if arg.is_none() => SensorSpec::default(),
        "noisy" => SensorSpec {
            model: SensorKind::Noisy,
            sigma: Some(num()?),
            ..SensorSpec::default()
        },
        "power" => SensorSpec {
            model: SensorKind::Power,
            exponent: Some(num()?),
            ..SensorSpec::default()
        },
        "drift" if arg.is_none() => SensorSpec {
            model: SensorKind::Drift,
            drift: vec![DriftSpec {
                robot: 0,
                step: Some(StepSpec { t: 20.0, h: 0.4 }),
                creep: None,
            }],
            ..SensorSpec::default()
        },
        _ => return None,
    })
}

/// The adversary presets, all on robot 3 from t = 0: `inflate` (offset +1),
/// `constant` (reports 5), `weight-grab` (rate 0.05 per second); `none`.
pub fn adversary_preset(v: &str) -> Option<Vec<AdversarySpec>> {
    let one = |kind, offset, value, rate| {
        Some(vec![AdversarySpec {
            robot: 3,
            kind,
            start: 0.0,
            offset,
            factor: None,
            value,
            rate,
        }])
    };
    match v {
        "none" => Some(Vec::new()),
        "inflate" => one(AdversaryKind::Inflate, Some(1.0), None, None),
        "constant" => one(AdversaryKind::Constant, None, Some(5.0), None),
        "weight-grab" => one(AdversaryKind::WeightGrab, None, None, Some(0.05)),
        _ => None,
    }
}
