//! Convergence order of the integrators on a short run: the error against a
//! fine-step reference shrinks like dt for Euler, dt^2 for Heun and dt^4 for
//! RK4 (measured as the ratio of errors when dt is halved).

use trustcov::simulation::{run, Method, Scenario};

fn scenario(method: Method, dt: f64) -> Scenario {
    let text = format!(
        r#"name = "order"
[environment]
polygon = [[0.0, 0.0], [10.0, 0.0], [12.0, 6.0], [5.0, 10.0], [-1.0, 7.0]]
[robots]
n = 6
positions = [[2.0, 2.0], [7.0, 1.5], [9.0, 5.0], [5.0, 8.0], [1.0, 6.0], [5.5, 4.5]]
w0 = [1.0, 1.4, 0.7, 1.0, 1.2, 0.9]
h = [1.0, 0.3, 1.1, 0.8, 1.0, 0.6]
[control]
law = "boundary"
k_p = 1.0
k_w = 1.0
[integration]
method = "{}"
dt = {dt}
t_end = 0.4
record_interval = 1.0
"#,
        method.name()
    );
    Scenario::from_toml_str(&text, "order", None).unwrap()
}

fn final_state(method: Method, dt: f64) -> Vec<f64> {
    let setup = scenario(method, dt).prepare().unwrap();
    let out = run(&setup, &mut |_, _| {});
    let f = &out.summary.final_state;
    assert!((f.t - 0.4).abs() < 1e-12);
    f.p.iter()
        .flat_map(|p| [p[0], p[1]])
        .chain(f.w.iter().copied())
        .collect()
}

fn error(a: &[f64], b: &[f64]) -> f64 {
    a.iter()
        .zip(b)
        .map(|(x, y)| (x - y).abs())
        .fold(0.0, f64::max)
}

#[test]
fn higher_order_methods_converge_faster() {
    let reference = final_state(Method::Rk4, 0.4 / 2000.0);
    let mut ratios = Vec::new();
    for method in [Method::Euler, Method::Heun, Method::Rk4] {
        let coarse = error(&final_state(method, 0.4 / 8.0), &reference);
        let fine = error(&final_state(method, 0.4 / 16.0), &reference);
        ratios.push((method, coarse, fine, coarse / fine));
    }
    eprintln!("{ratios:?}");
    let (_, e_coarse, e_fine, euler) = ratios[0];
    let (_, h_coarse, _, heun) = ratios[1];
    let (_, r_coarse, _, rk4) = ratios[2];
    assert!(e_fine < e_coarse, "{ratios:?}");
    assert!(
        (1.6..2.6).contains(&euler),
        "Euler is not first order: {ratios:?}"
    );
    assert!(heun > 3.0, "Heun is not second order: {ratios:?}");
    assert!(rk4 > 8.0, "RK4 is not of high order: {ratios:?}");
    assert!(h_coarse < e_coarse && r_coarse < h_coarse, "{ratios:?}");
}
