//! Config parsing: defaults, round trip, and one clear error per kind of bad input.

use turnover_core::params::{Config, GeometryKind};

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
    assert_eq!(c.geometry.kind, GeometryKind::Disk);
    assert_eq!(c.geometry.radius, Some(25.0));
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
