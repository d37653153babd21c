//! Config parsing: defaults, round trip, and one clear error per kind of bad input.

use turnover_core::params::{Config, Geometry};

const GOOD: &str = r#"
dt = 0.001
[geometry]
kind = "disk"
[[clones]]
name = "H"
degradation_factor = inf
[[clones]]
name = "L"
degradation_factor = -inf
[model]
growth_rate = 0.2
"#;

#[test]
fn defaults_fill_in_and_round_trip_exactly() {
    let c = Config::from_toml(GOOD, "good.toml").unwrap();
    assert_eq!(c.geometry, Geometry::Disk { radius: 25.0 });
    assert_eq!(c.model.growth_rate, 0.2);
    assert_eq!(c.model.stall_force, 3.16);
    assert_eq!(c.model.wall_stiffness, None, "omitted: follows K");
    assert_eq!(c.model.wall_k(), 100.0);
    assert_eq!(c.clones[0].degradation_factor, f64::INFINITY);
    assert_eq!(c.clones[1].degradation_factor, f64::NEG_INFINITY);
    let again = Config::from_toml(&c.to_toml(), "again").unwrap();
    assert_eq!(c, again);
}

fn error(text: &str) -> String {
    Config::from_toml(text, "bad.toml").unwrap_err().to_string()
}

#[test]
fn bad_inputs_name_the_field() {
    let clones = "[[clones]]\nname = \"A\"\ndegradation_factor = 0.0\n";
    let cases = [
        (format!("{clones}[model]\ngrowth_rte = 0.1"), "growth_rte"),
        (format!("{clones}[model]\ngrowth_rate = \"fast\""), "model.growth_rate"),
        (format!("dt = nan\n{clones}"), "dt"),
        (format!("dt = -0.001\n{clones}"), "dt"),
        (format!("{clones}[model]\ndeath_rate = -0.01"), "model.death_rate"),
        (format!("{clones}[geometry]\nkind = \"sphere\""), "geometry.kind"),
        (format!("{clones}[geometry]\nkind = \"disk\"\nradius = 0.0"), "geometry.radius"),
        (format!("{clones}[geometry]\nkind = \"disk\"\nsize = [5.0, 5.0]"), "geometry.size"),
        (format!("{clones}[geometry]\nkind = \"periodic-2d\"\nsize = [2.0, 50.0]"), "geometry.size[0]"),
        (format!("{clones}[model]\nlifecycle = 1"), "model.lifecycle"),
        (format!("{clones}threads = 1.5"), "threads"),
        ("[geometry]\nkind = \"disk\"".to_string(), "clones"),
        ("[[clones]]\nname = \"A\"\ndegradation_factor = nan".to_string(), "clones[0].degradation_factor"),
        (format!("{clones}{clones}"), "clones[1].name"),
        (format!("{clones}[model]\ndisk_rotational_drag = false"), "model.disk_rotational_drag"),
        (format!("{clones}[init]\nprotocol = \"magic\""), "init.protocol"),
        (format!("{clones}[run]\nseed = -1"), "run.seed"),
        ("dt = = 3".to_string(), "bad.toml"),
        (format!("{clones}[geometry]\nkind = \"periodic-2d\"\nsize = [1e6, 1e6]"), "geometry.size"),
        (format!("{clones}[geometry]\nkind = \"disk\"\nradius = 1e9"), "geometry.radius"),
        (format!("{clones}threads = 100000"), "threads"),
        (format!("{clones}[observe]\nannulus_count = 0"), "observe.annulus_count"),
        (format!("{clones}[observe]\nregions = {{ wall = [10] }}"), "observe.regions.wall"),
        (format!("{clones}[observe]\nevery = 0.0"), "observe.every"),
    ];
    for (text, field) in cases {
        let e = error(&text);
        assert!(e.starts_with(field) || e.contains(&format!("`{field}`")), "{field:?} not named first in: {e}");
    }
}

const ONE_CLONE: &str = "[[clones]]\nname = \"A\"\ndegradation_factor = 0.0\n";

#[test]
fn a_run_the_clock_cannot_count_is_refused_naming_the_field() {
    // t + dt == t from t = -1e300 on: the run would never end
    let e = error(&format!("{ONE_CLONE}[run]\nequilibration_time = 1e300"));
    assert!(e.starts_with("run.equilibration_time: got 1e300"), "{e}");
    assert!(e.contains("resolves a step of dt = 0.002 only for |t| <= 2^32 dt = 8589935"), "{e}");
    let e = error(&format!("{ONE_CLONE}[run]\nfinal_time = 1e300"));
    assert!(e.starts_with("run.final_time: got 1e300"), "{e}");
    // a tiny dt makes a default run too long for the clock: the field named is the end
    let e = error(&format!("dt = 1e-12\n{ONE_CLONE}"));
    assert!(e.starts_with("run.equilibration_time: got 1000"), "{e}");
    assert!(e.contains("dt = 1e-12"), "{e}");
    // the limit is 2^32 steps from t = 0 at either end, inclusive
    let limit = 4_294_967_296.0 * 2e-3;
    assert!(Config::from_toml(&format!("{ONE_CLONE}[run]\nfinal_time = {limit:?}"), "ok").is_ok());
    assert!(Config::from_toml(&format!("{ONE_CLONE}[run]\nfinal_time = {:?}", limit * 1.001), "x").is_err());
    // the paper's longest runs are far inside it
    let paper = format!("dt = 0.001\n{ONE_CLONE}[run]\nequilibration_time = 1000.0\nfinal_time = 100000.0");
    assert!(Config::from_toml(&paper, "paper").is_ok());
}

#[test]
fn messages_say_what_a_config_file_holds() {
    let e = error(&format!("{ONE_CLONE}[geometry]\nkind = \"periodic-2d\"\nsize = [3.0, 50.0]"));
    assert_eq!(e, "geometry.size[0]: got 3; is too small: a periodic side must be >= 3 (2R + skin) = 3.9");
    let e = error(&format!("{ONE_CLONE}[model]\ngrowth_rate = \"fast\""));
    assert_eq!(e, "model.growth_rate: invalid type: string \"fast\", expected a number");
    let e = error(&format!("{ONE_CLONE}[run]\nseed = \"x\""));
    assert_eq!(e, "run.seed: invalid type: string \"x\", expected an integer >= 0");
    let e = error(&format!("{ONE_CLONE}[model]\ngrowth_rat = 0.2"));
    assert_eq!(e, "model.growth_rat: unknown field `growth_rat`: did you mean `growth_rate`?");
    let e = error(&format!("gometry = {{ kind = \"disk\" }}\n{ONE_CLONE}"));
    assert_eq!(e, "gometry: unknown field `gometry`: did you mean `geometry`?");
    let e = error(&format!("{ONE_CLONE}[geometry]\nkind = \"perodic-2d\""));
    assert_eq!(e, "geometry.kind: unknown variant `perodic-2d`: did you mean `periodic-2d`?");
    // nothing close: the allowed names are listed
    let e = error(&format!("{ONE_CLONE}[model]\nviscosity = 1.0"));
    assert!(e.starts_with("model.viscosity: unknown field `viscosity`, expected one of `node_radius`"), "{e}");
    let e = error(&format!("{ONE_CLONE}[geometry]\nkind = \"sphere\""));
    assert!(e.contains("expected one of `periodic-1d`, `periodic-2d`, `disk`"), "{e}");
}

#[test]
fn a_geometry_holds_only_its_own_size_field() {
    let e = error(&format!("{ONE_CLONE}[geometry]\nkind = \"disk\"\nsize = [5.0, 5.0]"));
    assert_eq!(e, "geometry.size: is not a parameter of kind \"disk\" (its size is `radius`)");
    let e = error(&format!("{ONE_CLONE}[geometry]\nkind = \"periodic-1d\"\nradius = 5.0"));
    assert_eq!(e, "geometry.radius: is not a parameter of kind \"periodic-1d\" (its size is `length`)");
    let e = error(&format!("{ONE_CLONE}[geometry]\nkind = \"disk\"\nradius = \"big\""));
    assert_eq!(e, "geometry.radius: invalid type: string \"big\", expected a number");
    let e = error(&format!("{ONE_CLONE}[geometry]\nradius = 5.0"));
    assert!(e.starts_with("geometry.kind: missing field `kind`"), "{e}");
    let c = Config::from_toml(&format!("{ONE_CLONE}[geometry]\nkind = \"periodic-1d\""), "ok").unwrap();
    assert_eq!(c.geometry, Geometry::Periodic1d { length: 1000.0 });
    assert!(c.to_toml().contains("[geometry]\nkind = \"periodic-1d\"\nlength = 1000.0"), "{}", c.to_toml());
}
