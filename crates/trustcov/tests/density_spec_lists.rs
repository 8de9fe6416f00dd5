//! Fixed-length lists in `[density]` tables: a `mean` with other than two
//! values or a `covariance` that is not 2 x 2 is an error naming the field
//! (serde's arrays would silently drop the extra values).

use serde::Deserialize;
use trustcov::density::DensitySpec;

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct File {
    #[allow(dead_code)]
    density: DensitySpec,
}

fn parse_err(component: &str) -> String {
    let text = format!(
        "[density]\nkind = \"gaussian-mixture\"\nfloor = 0.1\ncomponents = [ {component} ]\n"
    );
    toml::from_str::<File>(&text).unwrap_err().to_string()
}

fn parses(component: &str) -> DensitySpec {
    let text = format!(
        "[density]\nkind = \"gaussian-mixture\"\nfloor = 0.1\ncomponents = [ {component} ]\n"
    );
    toml::from_str::<File>(&text).unwrap().density
}

#[test]
fn a_mean_with_three_values_is_refused() {
    let e = parse_err("{ mean = [1, 2, 3], sigma = 1 }");
    assert!(
        e.contains("`mean`") && e.contains("exactly 2 values, got 3"),
        "{e}"
    );
}

#[test]
fn a_mean_with_one_value_is_refused() {
    let e = parse_err("{ mean = [1], sigma = 1 }");
    assert!(e.contains("`mean`") && e.contains("got 1"), "{e}");
}

#[test]
fn a_covariance_with_an_extra_value_or_row_is_refused() {
    for bad in [
        "[[1, 0, 5], [0, 1]]",
        "[[1, 0], [0, 1], [0, 0]]",
        "[[1, 0], [0]]",
        "[[1, 0]]",
    ] {
        let e = parse_err(&format!("{{ mean = [1, 2], covariance = {bad} }}"));
        assert!(
            e.contains("`covariance`") && e.contains("2 x 2"),
            "{bad}: {e}"
        );
    }
}

#[test]
fn well_formed_lists_still_parse_to_the_values_written() {
    let DensitySpec::GaussianMixture { components, .. } =
        parses("{ mean = [1, 2], covariance = [[2, 0.5], [0.5, 3]] }")
    else {
        panic!("not a mixture")
    };
    assert_eq!(components[0].mean, [1.0, 2.0]);
    assert_eq!(components[0].covariance, Some([[2.0, 0.5], [0.5, 3.0]]));
    let DensitySpec::GaussianMixture { components, .. } = parses("{ mean = [4, 5], sigma = 1 }")
    else {
        panic!("not a mixture")
    };
    assert_eq!(components[0].covariance, None);
}
