use trustcov::model::TrustLaw;
use trustcov::simulation::scenario::Scenario;
use trustcov::simulation::sweep::run_metrics;
fn main() {
    let args: Vec<String> = std::env::args().collect();
    let base = &args[1];
    let extra = args
        .get(2)
        .cloned()
        .unwrap_or_default()
        .replace("\\n", "\n");
    let t_end: f64 = args.get(3).map(|s| s.parse().unwrap()).unwrap_or(100.0);
    for law in ["point", "boundary", "resilient", "fixed", "oracle"] {
        let text = format!("{}\n{}", Scenario::builtin_toml(base).unwrap(), extra);
        let mut s = Scenario::from_toml_str(&text, "probe", None).unwrap();
        s.control.law = law.parse::<TrustLaw>().unwrap();
        s.integration.t_end = t_end;
        let m = run_metrics(&s.prepare().unwrap());
        println!(
            "{law:10} S={:.5} Sh={:.5} W={:.5} spread={:.2e} hspread={:.2e} pc={:.2e}",
            m.sensing_cost,
            m.honest_sensing_cost,
            m.cost_w,
            m.spread,
            m.honest_spread,
            m.max_centroid_distance
        );
    }
}
