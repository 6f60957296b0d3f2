//! Parameters: every kind's string form round-trips; bad values name the parameter and the form.

use ferromol_core::*;

#[test]
fn every_kind_round_trips_through_its_string_form() {
    let mut g = Graph::new(ferromol_testkit::registry());
    let id = g.create_module("Everything", "e").unwrap();
    let sets = [
        ("flag", "false"),
        ("count", "7"),
        ("view::scale", "0.125"),
        ("mode", "PRETTY"),
        ("theme", "my-own-theme"),
        ("title", "tab\there"),
        ("input", "data/1crn.PDB"),
        ("background", "#10203040"),
        ("v2", "0.5;-1"),
        ("v3", "1;2;3"),
        ("v4", "0.1;0.2;0.3;0.4"),
        (
            "tf",
            r##"{"points":[{"x":0,"color":"#000000ff"},{"x":0.5,"color":"#ff0000ff"},{"x":1,"color":"#ffffffff"}],"interpolation":"step","range":[-1,1]}"##,
        ),
    ];
    for (name, text) in sets {
        assert!(
            g.set_param(&format!("::e::{name}"), text).unwrap(),
            "{name} changed"
        );
    }
    assert_eq!(
        g.param("::e::mode").unwrap(),
        "pretty",
        "enums are stored by canonical name"
    );
    for (spec, value, _) in g.params(id) {
        let text = value.to_string_form();
        assert_eq!(
            spec.parse(&text).unwrap(),
            value,
            "{} round-trips via `{text}`",
            spec.name
        );
    }
    assert_eq!(g.param("::e::background").unwrap(), "#10203040");
    assert_eq!(g.param("::e::v2").unwrap(), "0.5;-1");
}

#[test]
fn bad_values_name_the_parameter_and_the_accepted_form() {
    let mut g = Graph::new(ferromol_testkit::registry());
    g.create_module("Everything", "e").unwrap();
    let cases = [
        ("flag", "maybe", "true or false"),
        ("count", "11", "an integer in 0..=10"),
        ("count", "3.5", "an integer in 0..=10"),
        ("view::scale", "NaN", "a number in 0..=10"),
        ("mode", "slow", "one of fast, pretty"),
        ("input", "x.txt", "ending in .pdb, .cif"),
        ("background", "#12", "#RRGGBBAA"),
        ("v3", "1;2", "three numbers x;y;z"),
        ("tf", "{}", "JSON"),
    ];
    for (name, text, form) in cases {
        let err = g
            .set_param(&format!("::e::{name}"), text)
            .unwrap_err()
            .to_string();
        assert!(
            err.contains(&format!("::e::{name}")) && err.contains(form),
            "{name}={text}: {err}"
        );
    }
    // A clamping parameter clamps instead.
    g.set_param("::e::clamped", "99").unwrap();
    assert_eq!(g.param("::e::clamped").unwrap(), "10");
    assert!(matches!(
        g.set_param("::e::nothing", "1"),
        Err(GraphError::NoSuchParam(_))
    ));
}

#[test]
fn change_detection_and_defaults() {
    let mut g = Graph::new(ferromol_testkit::registry());
    let id = g.create_module("Everything", "e").unwrap();
    assert!(g.params(id).iter().all(|(_, _, is_default)| *is_default));
    assert!(
        !g.set_param("::e::count", "3").unwrap(),
        "same value: no change"
    );
    assert!(g.set_param("::e::count", "4").unwrap());
    // Buttons change on every press.
    assert!(g.set_param("::e::reset", "").unwrap());
    assert!(g.set_param("::e::reset", "").unwrap());
    let params = g.params(id);
    let (_, count, is_default) = params.iter().find(|(s, _, _)| s.name == "count").unwrap();
    assert_eq!((count.clone(), *is_default), (ParamValue::Int(4), false));
    let (spec, _, _) = params
        .iter()
        .find(|(s, _, _)| s.name == "view::scale")
        .unwrap();
    assert_eq!(spec.group(), "view");
    // Ints are accepted by float parameters (what Lua numbers look like).
    g.set_param_value("::e::view::scale", ParamValue::Int(2))
        .unwrap();
    assert_eq!(g.param("::e::view::scale").unwrap(), "2");
}
