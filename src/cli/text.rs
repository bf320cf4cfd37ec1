//! The readable day-by-day plan that `evplan solve` prints.

use std::fmt::Write;

use crate::eval::{Report, Stop};
use crate::instance::{Instance, Kind, Secs};
use crate::io::plan::PlanJson;

fn hm(inst: &Instance, s: Secs) -> String {
    inst.at(s).format("%H:%M").to_string()
}

fn duration(minutes: f64) -> String {
    let m = minutes.round() as i64;
    if m >= 60 {
        format!("{}h{:02}", m / 60, m % 60)
    } else {
        format!("{m} min")
    }
}

/// The plan as text: a header, then each day's stops.
pub fn plan(inst: &Instance, route: &[Stop], plan: &PlanJson) -> String {
    let r = Report::new(inst, route);
    let mut out = String::new();
    let c = &plan.components;
    let _ = writeln!(
        out,
        "{} — {}, {}, f = {:.6}",
        plan.trip,
        plan.solver,
        plan.status_text(),
        plan.objective
    );
    if let Some(b) = plan.bound {
        let _ = writeln!(out, "proven bound {b:.6}");
    }
    let _ = writeln!(
        out,
        "{:.1} km driven · {} of day time · {:.1} km range at the end · {} charging stop(s)",
        c.distance_km,
        duration(c.day_minutes),
        c.end_range_km,
        c.charging_stops
    );
    let mut day = 0;
    let _ = write!(out, "");
    for (sr, sj) in r.stops.iter().zip(&plan.stops) {
        let v = &sr.visit;
        if v.day != day {
            day = v.day;
            let first = if day == 1 { 0 } else { v.arrive - v.leg_s };
            let _ = writeln!(
                out,
                "\nDay {} — {}",
                day,
                inst.at(v.arrive).format("%a %d %b")
            );
            if day == 1 {
                let _ = writeln!(
                    out,
                    "  {}  leave {:<28} range {:>6.1} km",
                    hm(inst, r.start_depart),
                    inst.start_place,
                    inst.k0
                );
            } else {
                let _ = writeln!(out, "  {}  leave", hm(inst, first));
            }
        }
        let ev = &inst.events[sr.stop.ev as usize];
        let w = &inst.windows[sr.stop.ev as usize];
        let what = match w.kind {
            Kind::Fixed => "fixed",
            Kind::Flexible => "errand",
            Kind::Separator => "night",
        };
        let place = if ev.cands.len() > 1 {
            format!(" @ {}", inst.locs[sr.stop.loc as usize].name)
        } else {
            String::new()
        };
        let wait = v.begin - v.arrive - v.walk_s;
        let wait = if wait > 60 && w.kind != Kind::Separator {
            format!("  wait {}", duration(wait as f64 / 60.0))
        } else {
            String::new()
        };
        let _ = writeln!(
            out,
            "  {}  {:<28} {}–{} {:<6}  +{:>5.1} km {:>5}  range {:>6.1} km{}",
            hm(inst, v.arrive),
            format!("{}{}", ev.name, place),
            hm(inst, v.begin),
            hm(inst, v.end),
            what,
            v.leg_km,
            duration(v.leg_s as f64 / 60.0),
            v.range_km,
            wait
        );
        if let Some(ch) = &sj.charge {
            let soc = |k: f64| 100.0 * k.max(inst.kmin) / inst.kmax;
            let cost = if ch.charging_cost > 0.0 {
                format!(", costs {:.2}", ch.charging_cost)
            } else {
                String::new()
            };
            let _ = writeln!(
                out,
                "         ⚡ charge at {} ({:.0} kW), walk {:.0} min each way, +{:.1} km ({:.0}→{:.0} %){}; backups: {}",
                ch.station,
                ch.power_kw,
                ch.walk_min,
                ch.gain_km,
                soc(v.range_km),
                soc(v.range_km.max(inst.kmin) + ch.gain_km),
                cost,
                if ch.backups.is_empty() {
                    "none".to_string()
                } else {
                    ch.backups.join(", ")
                }
            );
        }
    }
    let e = &r.end;
    let _ = writeln!(
        out,
        "  {}  arrive {:<27} +{:>5.1} km {:>5}  range {:>6.1} km",
        hm(inst, e.arrive),
        inst.end_place,
        e.leg_km,
        duration(e.leg_s as f64 / 60.0),
        e.range_km
    );
    if plan.charging_cost > 0.0 {
        let _ = writeln!(out, "  charging costs {:.2} in all", plan.charging_cost);
    }
    if !plan.diagnostics.is_empty() {
        let _ = writeln!(out, "\nproblems:");
        for d in &plan.diagnostics {
            let _ = writeln!(out, "  - {d}");
        }
    }
    out
}
