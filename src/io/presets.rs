//! Vehicle presets (`assets/vehicles.toml`): common cars with the public
//! source of their numbers. `[vehicle] preset = "id"` fills every field the
//! trip does not set (`range_km` and `reserve_km` always come from the trip).

use std::sync::OnceLock;

use serde::Deserialize;

use crate::model::CurvePoint;

/// The presets file, embedded.
const PRESETS_TOML: &str = include_str!("../../assets/vehicles.toml");

/// One preset car.
#[derive(Debug, Clone, PartialEq)]
pub struct Preset {
    /// The id a trip names in `preset = "..."`.
    pub id: String,
    /// Make, model and battery, for people.
    pub name: String,
    /// Where the numbers come from.
    pub source: String,
    /// Full range: usable kWh / consumption × 100, km.
    pub max_range_km: f64,
    /// kWh per 100 km.
    pub consumption_kwh_per_100km: f64,
    /// Highest DC power, kW.
    pub max_dc_kw: f64,
    /// Highest AC power, kW.
    pub max_ac_kw: f64,
    /// Plug types.
    pub plugs: Vec<String>,
    /// DC charging curve.
    pub dc_curve: Vec<CurvePoint>,
    /// AC charging curve.
    pub ac_curve: Vec<CurvePoint>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawPreset {
    id: String,
    name: String,
    source: String,
    usable_kwh: f64,
    consumption_kwh_per_100km: f64,
    max_dc_kw: f64,
    max_ac_kw: f64,
    plugs: Vec<String>,
    dc_curve: Vec<[f64; 2]>,
    ac_curve: Vec<[f64; 2]>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct File {
    preset: Vec<RawPreset>,
}

fn points(p: &[[f64; 2]]) -> Vec<CurvePoint> {
    p.iter()
        .map(|&[soc_pct, kw]| CurvePoint { soc_pct, kw })
        .collect()
}

/// Every preset, in the file's order (empty only if the embedded file were
/// broken, which a unit test rules out).
pub fn all() -> &'static [Preset] {
    static ALL: OnceLock<Vec<Preset>> = OnceLock::new();
    ALL.get_or_init(|| {
        let Ok(file) = toml::from_str::<File>(PRESETS_TOML) else {
            return Vec::new();
        };
        file.preset
            .into_iter()
            .map(|p| Preset {
                max_range_km: (p.usable_kwh / p.consumption_kwh_per_100km * 100.0).round(),
                id: p.id,
                name: p.name,
                source: p.source,
                consumption_kwh_per_100km: p.consumption_kwh_per_100km,
                max_dc_kw: p.max_dc_kw,
                max_ac_kw: p.max_ac_kw,
                plugs: p.plugs,
                dc_curve: points(&p.dc_curve),
                ac_curve: points(&p.ac_curve),
            })
            .collect()
    })
}

/// The preset with this id.
pub fn find(id: &str) -> Option<&'static Preset> {
    all().iter().find(|p| p.id == id)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::validate::validate;

    #[test]
    fn every_preset_loads_and_validates() {
        assert!(all().len() >= 4);
        for p in all() {
            let text = format!(
                "format = 1\n[vehicle]\npreset = \"{}\"\nrange_km = 100\nreserve_km = 20\n\
                 [[place]]\nid = \"home\"\nlat = 49.0\nlon = 12.0\n\
                 [start]\nplace = \"home\"\nat = 2026-12-14T07:00:00\n\
                 [[event]]\nkind = \"flexible\"\nid = \"a\"\nduration = \"1h\"\nlat = 49.01\nlon = 12.0\n",
                p.id
            );
            let t = crate::io::parse(&text, "preset.toml")
                .unwrap_or_else(|e| panic!("{}: {e}", p.id))
                .trip;
            assert!(validate(&t).iter().all(|i| !i.is_error()), "{}", p.id);
            assert_eq!(t.vehicle.max_range_km, p.max_range_km);
            assert_eq!(t.vehicle.curves.dc.as_deref(), Some(&p.dc_curve[..]));
            assert_eq!(t.vehicle.preset.as_deref(), Some(p.id.as_str()));
            // Saved and loaded again: the same trip.
            let again = crate::io::parse(&crate::io::to_toml(&t), "again.toml")
                .unwrap_or_else(|e| panic!("{}: {e}", p.id))
                .trip;
            assert_eq!(again, t);
        }
    }

    #[test]
    fn trip_fields_win_over_the_preset_and_unknown_ids_are_errors() {
        let base = "format = 1\n[vehicle]\npreset = \"vw-id3-pro\"\nrange_km = 100\nreserve_km = 20\nmax_dc_kw = 50\n\
             [[place]]\nid = \"home\"\nlat = 49.0\nlon = 12.0\n\
             [start]\nplace = \"home\"\nat = 2026-12-14T07:00:00\n\
             [[event]]\nkind = \"flexible\"\nid = \"a\"\nduration = \"1h\"\nlat = 49.01\nlon = 12.0\n";
        let t = crate::io::parse(base, "t.toml").expect("loads").trip;
        assert_eq!(t.vehicle.max_dc_kw, 50.0);
        assert_eq!(t.vehicle.max_ac_kw, 11.0);
        let bad = base.replace("vw-id3-pro", "no-such-car");
        let err = crate::io::parse(&bad, "t.toml")
            .expect_err("unknown preset")
            .to_string();
        assert!(
            err.contains("t.toml:3") && err.contains("E050") && err.contains("vw-id3-pro"),
            "{err}"
        );
        let missing = base.replace("preset = \"vw-id3-pro\"\n", "");
        let err = crate::io::parse(&missing, "t.toml")
            .expect_err("missing fields")
            .to_string();
        assert!(
            err.contains("max_range_km") && err.contains("E004"),
            "{err}"
        );
    }

    #[test]
    fn bad_curves_name_file_line_and_point() {
        let text = "format = 1\n[vehicle]\npreset = \"vw-id3-pro\"\nrange_km = 100\nreserve_km = 20\n\
             dc_curve = [[0, 50], [60, 40], [40, 30], [100, 10]]\n\
             ac_curve = [[0, 11], [90, -1]]\n\
             [[place]]\nid = \"home\"\nlat = 49.0\nlon = 12.0\n\
             [start]\nplace = \"home\"\nat = 2026-12-14T07:00:00\n\
             [[event]]\nkind = \"flexible\"\nid = \"a\"\nduration = \"1h\"\nlat = 49.01\nlon = 12.0\n";
        let err = crate::io::parse(text, "c.toml")
            .expect_err("bad curves")
            .to_string();
        assert!(
            err.contains("c.toml:6") && err.contains("dc_curve[2]") && err.contains("E047"),
            "{err}"
        );
        assert!(
            err.contains("c.toml:7") && err.contains("ac_curve[1]") && err.contains("E048"),
            "{err}"
        );
    }
}
