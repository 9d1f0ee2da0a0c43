//! The text tables a person reads: `tvl solve` (band levels per track, band
//! IL per comparison, excitations, the limit, sweeps), `tvl optimize` (the
//! cheapest design and the Pareto front) and `tvl damping`.

use std::io::{self, Write};

use tvl_parser::syntax::{Item, Stmt, StmtKind, SyntaxTree};
use tvl_solver::levels::{Excited, LimitReport};
use tvl_solver::SweepSolution;

use super::Solved;
use crate::damping::Point;
use crate::number::{self, db, hz};
use crate::optimize::{Design, Outcome};

/// `tvl solve --format table`.
pub fn solve(w: &mut dyn Write, s: &Solved) -> io::Result<()> {
    tracks(w, s)?;
    excited(w, s, s.excited)?;
    for l in s.limits {
        limit(w, s, l)?;
    }
    requirements(w, s)?;
    sweeps(w, s, s.tree, s.sweeps)
}

/// The `require` statements per track, on the track as written.
fn requirements(w: &mut dyn Write, s: &Solved) -> io::Result<()> {
    for (ti, list) in s.requirements {
        writeln!(w)?;
        let broken = list.iter().filter(|m| !m.pass).count();
        writeln!(w, "requirements of track {}: {} of {} met", s.track(*ti), list.len() - broken, list.len())?;
        for m in list {
            writeln!(w, "  {}", crate::requirements::line(m))?;
        }
    }
    Ok(())
}

/// Per track its band levels, per comparison its band insertion losses.
fn tracks(w: &mut dyn Write, s: &Solved) -> io::Result<()> {
    let (model, sol) = (s.model, s.solution);
    writeln!(w, "{}", s.name)?;
    for (ti, (t, track)) in sol.tracks.iter().zip(&model.tracks).enumerate() {
        let g = &track.grid;
        let cost = model.track_cost(ti).map(|c| format!(", cost {} per m", number::money(c))).unwrap_or_default();
        writeln!(w)?;
        writeln!(
            w,
            "track {} — {} node{}, {} frequenc{} {}–{} Hz, footprint {} m²{cost}",
            t.name,
            t.nodes.len(),
            if t.nodes.len() == 1 { "" } else { "s" },
            g.len(),
            if g.len() == 1 { "y" } else { "ies" },
            hz(g.frequency(0)),
            hz(g.frequency(g.len() - 1)),
            number::fixed(t.footprint_area_m2, 3)
        )?;
        writeln!(w, "  {:>8}  {:>12}  {:>12}  {:>12}", "band Hz", "L_v dB", "L_v dB", "L_F dB")?;
        writeln!(w, "  {:>8}  {:>12}  {:>12}  {:>12}", "", "re 1e-9 m/s", "re 5e-8 m/s", "re 1 N")?;
        let (_, din) = tvl_solver::levels::velocity_levels(&t.bands);
        for (i, nom) in t.bands.layout.nominal_hz.iter().enumerate() {
            writeln!(
                w,
                "  {:>8}  {:>12}  {:>12}  {:>12}",
                hz(*nom),
                db(t.bands.floor_velocity_db[i]),
                db(din[i]),
                db(t.bands.floor_force_db[i])
            )?;
        }
        if let Some(r) = &t.rail {
            rail(w, t, r)?;
        }
    }
    for c in &sol.comparisons {
        let (t, r) = (s.track(c.track), s.track(c.reference));
        writeln!(w)?;
        writeln!(w, "insertion loss of {t} against {r} (positive: {t} transmits less)")?;
        writeln!(w, "  {:>8}  {:>10}  {:>10}", "band Hz", "IL_F dB", "IL_a dB")?;
        for (i, nom) in c.bands.layout.nominal_hz.iter().enumerate() {
            writeln!(
                w,
                "  {:>8}  {:>10}  {:>10}",
                hz(*nom),
                db(c.bands.il_force_db[i]),
                db(c.bands.il_acceleration_db[i])
            )?;
        }
    }
    Ok(())
}

/// A rail track's rail: per band the decay rate, the point receptance at
/// the wheel, the share of the wheel force the sleeper under it takes and
/// the floor level of the column under the wheel.
fn rail(w: &mut dyn Write, t: &tvl_solver::TrackSolution, r: &tvl_solver::rail_track::RailSolution) -> io::Result<()> {
    let layout = &t.bands.layout;
    let support = match r.rail.support {
        tvl_solver::rail::Support::Continuous => "continuous support".to_string(),
        tvl_solver::rail::Support::Discrete { sleepers, at } => format!(
            "{sleepers} sleepers, wheel {}",
            if at == tvl_solver::rail::At::Midspan { "at midspan" } else { "above a sleeper" }
        ),
    };
    let beam = match r.rail.section.beam {
        tvl_solver::rail::Beam::Euler => "Euler–Bernoulli",
        tvl_solver::rail::Beam::Timoshenko { .. } => "Timoshenko",
    };
    writeln!(w, "  rail {} ({beam}, {support}); the floor above is the sum over the sleepers' columns", r.component)?;
    writeln!(w, "  {:>8}  {:>10}  {:>12}  {:>10}  {:>12}", "band Hz", "DR dB/m", "|α_R| m/N", "F_s/F", "L_v dB")?;
    writeln!(w, "  {:>8}  {:>10}  {:>12}  {:>10}  {:>12}", "", "EN 15461", "at the wheel", "sleeper", "under wheel")?;
    for (i, nom) in layout.nominal_hz.iter().enumerate() {
        writeln!(
            w,
            "  {:>8}  {:>10}  {:>12}  {:>10}  {:>12}",
            hz(*nom),
            number::fixed(r.decay_db_per_m[i], 2),
            number::sci(r.receptance_band[i], 3),
            number::fixed(r.sleeper_share_band[i], 3),
            db(r.under_wheel_velocity_db[i])
        )?;
    }
    Ok(())
}

/// Per excited track: the band force and the floor velocity levels it gives.
fn excited(w: &mut dyn Write, s: &Solved, excited: &[Excited]) -> io::Result<()> {
    for x in excited {
        let t = &s.solution.tracks[x.track];
        let (lv, din) = x.velocity_db();
        let f = x.force_db();
        writeln!(w)?;
        let name = if x.name != x.kind { format!(" {}", x.name) } else { String::new() };
        writeln!(
            w,
            "track {} under its {}{name} at {} (band force replaces the unit load)",
            t.name, x.kind, x.component
        )?;
        writeln!(w, "  {:>8}  {:>12}  {:>12}  {:>12}", "band Hz", "F dB", "L_v dB", "L_v dB")?;
        writeln!(w, "  {:>8}  {:>12}  {:>12}  {:>12}", "", "re 1 N", "re 1e-9 m/s", "re 5e-8 m/s")?;
        for (i, nom) in t.bands.layout.nominal_hz.iter().enumerate() {
            writeln!(w, "  {:>8}  {:>12}  {:>12}  {:>12}", hz(*nom), db(f[i]), db(lv[i]), db(din[i]))?;
        }
    }
    Ok(())
}

/// One receiver's noise-limit section: per track the room levels per band
/// (and the per-band limit, if any), the total in dB(A), pass/fail and the
/// margin under the governing excitation (each excitation's total when there
/// are several); then how many tracks meet it and the cheapest of them.
fn limit(w: &mut dyn Write, s: &Solved, l: &LimitReport) -> io::Result<()> {
    writeln!(w)?;
    let what = match l.limit_dba {
        Some(x) => format!("noise limit {} dB(A)", number::level(x)),
        None => "per-band noise limit".to_string(),
    };
    let whom = if s.limits.len() > 1 || l.receiver != l.transfer {
        format!(" at receiver {}", l.receiver)
    } else {
        String::new()
    };
    writeln!(
        w,
        "{what} in the room{whom}, transfer {} ({} method): L_p = L_v(re 1e-9 m/s) + transfer",
        l.transfer,
        l.method.as_str()
    )?;
    let bands = !l.band_limits.is_empty();
    if bands && l.limit_dba.is_some() {
        writeln!(w, "  and per band: L_p ≤ the band's limit (unweighted, dB re 20 µPa)")?;
    }
    if l.safety_margin_db != 0.0 {
        writeln!(
            w,
            "  safety margin {} dB: a track passes when every level is at most its limit − {} dB (margins below are limit − level)",
            number::level(l.safety_margin_db),
            number::level(l.safety_margin_db)
        )?;
    }
    for a in &l.tracks {
        let r = &a.levels;
        writeln!(w)?;
        let under = match (
            &a.excitation,
            s.excited.iter().find(|x| x.track == a.track && Some(&x.name) == a.excitation.as_ref()),
        ) {
            (Some(_), Some(x)) if a.under.len() > 1 => {
                format!(" (under its {} {} at {}, the worst of {})", x.kind, x.name, x.component, a.under.len())
            }
            (Some(_), Some(x)) if x.name != x.kind => format!(" (under its {} {} at {})", x.kind, x.name, x.component),
            (Some(_), Some(x)) => format!(" (under its {} at {})", x.kind, x.component),
            _ => String::new(),
        };
        let cost =
            s.model.track_cost(a.track).map(|c| format!(", cost {} per m", number::money(c))).unwrap_or_default();
        writeln!(
            w,
            "track {}{under} — {} dB(A): {}, margin {} dB{cost}",
            s.track(a.track),
            number::level(r.total_dba),
            if a.pass { "PASS" } else { "FAIL" },
            number::signed(a.margin_db)
        )?;
        if a.under.len() > 1 {
            for j in &a.under {
                writeln!(
                    w,
                    "  under {}: {} dB(A), margin {} dB, {}",
                    j.excitation.as_deref().unwrap_or("its loads"),
                    number::level(j.levels.total_dba),
                    number::signed(j.margin_db),
                    if j.pass { "PASS" } else { "FAIL" }
                )?;
            }
        }
        if bands {
            writeln!(
                w,
                "  {:>8}  {:>9}  {:>9}  {:>9}  {:>9}  {:>9}  {:>9}  {:>9}",
                "band Hz", "L_v dB", "transfer", "L_p dB", "limit dB", "margin dB", "A dB", "L_pA dBA"
            )?;
        } else {
            writeln!(
                w,
                "  {:>8}  {:>9}  {:>9}  {:>9}  {:>9}  {:>9}",
                "band Hz", "L_v dB", "transfer", "L_p dB", "A dB", "L_pA dBA"
            )?;
        }
        for i in 0..r.nominal_hz.len() {
            if bands {
                let m = a.band_margin_db.get(i).copied().unwrap_or(f64::NAN);
                writeln!(
                    w,
                    "  {:>8}  {:>9}  {:>9}  {:>9}  {:>9}  {:>9}  {:>9}  {:>9}",
                    hz(r.nominal_hz[i]),
                    db(r.velocity_db[i]),
                    db(r.transfer_db[i]),
                    db(r.room_db[i]),
                    db(r.room_db[i] + m),
                    number::signed(m),
                    db(r.a_weighting_db[i]),
                    db(r.room_dba[i])
                )?;
            } else {
                writeln!(
                    w,
                    "  {:>8}  {:>9}  {:>9}  {:>9}  {:>9}  {:>9}",
                    hz(r.nominal_hz[i]),
                    db(r.velocity_db[i]),
                    db(r.transfer_db[i]),
                    db(r.room_db[i]),
                    db(r.a_weighting_db[i]),
                    db(r.room_dba[i])
                )?;
            }
        }
    }
    let failed = l.tracks.iter().filter(|a| !a.pass).count();
    writeln!(w)?;
    let (met, n) = (l.tracks.len() - failed, l.tracks.len());
    let verb = if met == 1 { "meets" } else { "meet" };
    writeln!(w, "{met} of {n} tracks {verb} the limit{whom}")?;
    if let Some((a, c)) = super::cheapest_passing(s.model, l) {
        writeln!(
            w,
            "cheapest track that meets the limit{whom}: {} (cost {} per m, {} dB(A))",
            s.track(a.track),
            number::money(c),
            number::level(a.levels.total_dba)
        )?;
    }
    Ok(())
}

/// The unit each `sweep` statement of track `track` wrote its range in (that
/// of its first bound, else its second), in statement order: `(text, SI
/// factor)`, `None` for bare numbers.
pub fn written_units(tree: &SyntaxTree, track: &str) -> Vec<Option<(String, f64)>> {
    let Some(block) = tree.items.iter().find_map(|i| match i {
        Item::Track(b) if b.name.as_ref().is_some_and(|n| n.text == track) => Some(b),
        _ => None,
    }) else {
        return Vec::new();
    };
    block
        .body
        .iter()
        .filter_map(|i| match i {
            Item::Stmt(Stmt { kind: StmtKind::Sweep { range, .. }, .. }) => Some(range),
            _ => None,
        })
        .map(|r| {
            let u = r.from.unit.as_ref().or(r.to.unit.as_ref())?;
            let f = tvl_parser::registry::unit_factor(&u.text)?;
            (f.is_finite() && f != 0.0).then(|| (u.text.clone(), f))
        })
        .collect()
}

/// Per sweep: the band floor velocity levels against each point, and per
/// comparison the band IL_a against each point; the swept values in the unit
/// the file wrote them in.
fn sweeps(w: &mut dyn Write, s: &Solved, tree: &SyntaxTree, sweeps: &[SweepSolution]) -> io::Result<()> {
    for sw in sweeps {
        let track = s.model.tracks[sw.track].name.as_str();
        let units = written_units(tree, track);
        let unit = |i: usize| units.get(i).cloned().flatten();
        let names: Vec<String> = sw
            .parameters
            .iter()
            .enumerate()
            .map(|(i, p)| match unit(i) {
                Some((u, _)) => format!("{p} ({u})"),
                None => p.clone(),
            })
            .collect();
        let widths: Vec<usize> = names.iter().map(|n| (n.chars().count() + 1).max(14)).collect();
        let head: String = names.iter().zip(&widths).map(|(n, &wd)| format!("{n:>wd$}")).collect();
        let bands: String = sw.nominal_hz.iter().map(|&n| format!("{:>7}", hz(n))).collect();
        let rows = |w: &mut dyn Write, data: &[Vec<f64>]| -> io::Result<()> {
            writeln!(w, "  {head}{bands}")?;
            for (vals, row) in sw.values.iter().zip(data) {
                let v: String = vals
                    .iter()
                    .enumerate()
                    .map(|(i, &x)| format!("{:>wd$}", number::value(unit(i).map_or(x, |(_, f)| x / f)), wd = widths[i]))
                    .collect();
                let r: String = row.iter().map(|&x| format!("{:>7}", number::level(x))).collect();
                writeln!(w, "  {v}{r}")?;
            }
            Ok(())
        };
        writeln!(w)?;
        writeln!(
            w,
            "sweep of {track} over {} ({} points, values as the file writes them): floor velocity L_v, dB re \
             1e-9 m/s, per band (Hz)",
            sw.parameters.join(" × "),
            sw.values.len()
        )?;
        rows(w, &sw.floor_velocity_db)?;
        for c in &sw.comparisons {
            writeln!(w)?;
            writeln!(
                w,
                "sweep of {track} against {}: insertion loss IL_a, dB, per band (Hz)",
                s.model.tracks[c.reference].name
            )?;
            rows(w, &c.il_acceleration_db)?;
        }
    }
    Ok(())
}

/// A design in words: its track and the values chosen.
pub fn describe(d: &Design) -> String {
    let c: Vec<String> = d.choices.iter().map(|(k, v)| format!("{k}={v}")).collect();
    if c.is_empty() {
        format!("{} (as written)", d.track)
    } else {
        format!("{} with {}", d.track, c.join(" "))
    }
}

/// `tvl optimize --format table`: how many designs meet the limit, the
/// cheapest of them, the shortlist, the Pareto front and the sensitivity
/// of the optimum to each choice.
pub fn optimize(w: &mut dyn Write, name: &str, o: &Outcome) -> io::Result<()> {
    let money = |c: Option<f64>| c.map_or_else(String::new, number::money);
    let and = if o.requirements.is_empty() { "" } else { " and every requirement" };
    // One receiver with a dB(A) limit alone and one excitation: levels say it all.
    let simple = match o.receivers.as_slice() {
        [r] => r.band_limits.is_empty() && r.limit_dba.is_some() && r.safety_margin_db == 0.0,
        _ => false,
    } && !o.several_excitations;
    if simple {
        writeln!(
            w,
            "{name}: {} designs, {} meet the limit of {} dB(A){and}",
            o.designs,
            o.compliant,
            number::level(o.limit_dba)
        )?;
    } else {
        let limits: Vec<String> = o.receivers.iter().map(crate::optimize::describe_limit).collect();
        writeln!(
            w,
            "{name}: {} designs, {} meet the limit{} {}{and}",
            o.designs,
            o.compliant,
            if limits.len() == 1 { "" } else { "s" },
            limits.join("; ")
        )?;
    }
    for r in &o.requirements {
        writeln!(w, "  require {r}")?;
    }
    writeln!(w)?;
    let governing = |d: &Design| {
        let exc = d.excitation.as_ref().map(|e| format!(" under {e}")).unwrap_or_default();
        format!("receiver {}{exc}", d.receiver)
    };
    match &o.cheapest {
        Some(d) if simple => {
            writeln!(
                w,
                "cheapest design that meets the limit: {}\n  cost {} per m, {} dB(A), margin {} dB",
                describe(d),
                money(d.cost_per_m),
                number::level(d.total_dba),
                number::signed(d.margin_db)
            )?;
        }
        Some(d) => {
            writeln!(
                w,
                "cheapest design that meets the limits: {}\n  cost {} per m; governing: {}, {} dB(A), margin {} dB",
                describe(d),
                money(d.cost_per_m),
                governing(d),
                number::level(d.total_dba),
                number::signed(d.margin_db)
            )?;
            for r in &d.receivers {
                let exc = r.excitation.as_ref().map(|e| format!(" under {e}")).unwrap_or_default();
                writeln!(
                    w,
                    "  receiver {}{exc}: {} dB(A), margin {} dB, {}",
                    r.receiver,
                    number::level(r.total_dba),
                    number::signed(r.margin_db),
                    if r.pass { "PASS" } else { "FAIL" }
                )?;
            }
        }
        None => writeln!(w, "no design with a cost meets the limit")?,
    }
    if let Some(d) = &o.cheapest {
        for m in &d.requirements {
            writeln!(w, "  {}", crate::requirements::line(m))?;
        }
    }
    for c in &o.continuous {
        continuous(w, c)?;
    }
    let rows = |w: &mut dyn Write, title: &str, list: &[Design]| -> io::Result<()> {
        writeln!(w)?;
        writeln!(w, "{title}")?;
        if simple {
            writeln!(w, "  {:>10}  {:>8}  {:>5}  design", "cost /m", "dB(A)", "")?;
        } else {
            writeln!(w, "  {:>10}  {:>8}  {:>8}  {:>5}  design (governing)", "cost /m", "over dB", "dB(A)", "")?;
        }
        for d in list {
            if simple {
                writeln!(
                    w,
                    "  {:>10}  {:>8}  {:>5}  {}",
                    money(d.cost_per_m),
                    number::level(d.total_dba),
                    if d.pass { "PASS" } else { "FAIL" },
                    describe(d)
                )?;
            } else {
                writeln!(
                    w,
                    "  {:>10}  {:>8}  {:>8}  {:>5}  {} ({})",
                    money(d.cost_per_m),
                    number::signed(d.exceedance_db),
                    number::level(d.total_dba),
                    if d.pass { "PASS" } else { "FAIL" },
                    describe(d),
                    governing(d)
                )?;
            }
            let broken: Vec<&str> = d.requirements.iter().filter(|m| !m.pass).map(|m| m.requirement.as_str()).collect();
            if !broken.is_empty() {
                writeln!(w, "  {:>10}  {:>8}  {:>5}  breaks {}", "", "", "", broken.join(", "))?;
            }
        }
        Ok(())
    };
    if o.shortlist.len() > 1 {
        rows(w, &format!("Shortlist (the {} cheapest that meet the limit):", o.shortlist.len()), &o.shortlist)?;
    }
    let front = if simple {
        "Pareto front (cost against room level):"
    } else {
        "Pareto front (cost against the governing exceedance over limit − margin):"
    };
    rows(w, front, &o.pareto)?;
    if !o.sensitivity.is_empty() {
        writeln!(w)?;
        let of = if o.cheapest.is_some() { "the cheapest compliant design" } else { "the quietest design" };
        writeln!(w, "Sensitivity (each choice over its values, the others as in {of}):")?;
        writeln!(w, "  {:<24}  {:>12}  {:>10}  {:>8}  {:>5}", "choice", "value", "cost /m", "dB(A)", "")?;
        for s in &o.sensitivity {
            for (k, v) in s.values.iter().enumerate() {
                writeln!(
                    w,
                    "  {:<24}  {:>12}  {:>10}  {:>8}  {:>5}{}",
                    if k == 0 { s.choice.as_str() } else { "" },
                    v.value,
                    money(v.cost_per_m),
                    number::level(v.total_dba),
                    if v.pass { "PASS" } else { "FAIL" },
                    if v.optimum { "  <" } else { "" }
                )?;
            }
            writeln!(
                w,
                "  {:<24}  level range {} dB{}",
                "",
                number::level(s.level_range_db),
                s.cost_range.map_or_else(String::new, |c| format!(", cost range {} per m", number::money(c)))
            )?;
        }
    }
    Ok(())
}

/// `tvl damping --format table`: one point as a list, a curve as a table.
pub fn damping(w: &mut dyn Write, subsystems: usize, seed: u64, damp: f64, points: &[Point]) -> io::Result<()> {
    let pct = |x: f64| number::fixed(100.0 * x, 1);
    let ratio = |x: f64| number::fixed(x, 4);
    writeln!(
        w,
        "apparent damping of {subsystems} random spring–mass–spring paths (seed {seed}, material damping {} %)",
        pct(damp)
    )?;
    if let [p] = points {
        writeln!(w, "  cov                  {} %", pct(p.cov))?;
        writeln!(w, "  ξ, half-power        {}", ratio(p.half_power))?;
        writeln!(w, "  ξ, least squares     {}", ratio(p.least_squares))?;
        writeln!(w, "  f₀ / f₀ of the mean  {}", ratio(p.resonance_ratio))?;
    } else {
        writeln!(w, "   cov %   ξ half-power   ξ least squares   f₀/f₀,mean")?;
        for p in points {
            writeln!(
                w,
                "{:>8}   {:>12}   {:>15}   {:>10}",
                pct(p.cov),
                ratio(p.half_power),
                ratio(p.least_squares),
                ratio(p.resonance_ratio)
            )?;
        }
    }
    Ok(())
}

/// What the continuous search of one track did and found.
fn continuous(w: &mut dyn Write, c: &crate::optimize::Continuous) -> io::Result<()> {
    writeln!(w)?;
    let ranges: Vec<String> =
        c.choices.iter().zip(&c.ranges).zip(&c.tolerances).map(|((p, r), t)| format!("{p} {r} (tol {t})")).collect();
    writeln!(
        w,
        "Continuous choice{} of {}: {}; {}, {} values evaluated over {} design{}",
        if c.choices.len() > 1 { "s" } else { "" },
        c.track,
        ranges.join(", "),
        c.method,
        c.evaluations,
        c.designs,
        if c.designs == 1 { "" } else { "s" }
    )?;
    match &c.answer {
        Some(a) => {
            for ((p, v), b) in c.choices.iter().zip(&a.values).zip(&a.brackets) {
                match b {
                    Some([f, ok]) => writeln!(w, "  cheapest compliant {p} = {v} (bracket {f} fails, {ok} meets)")?,
                    None => writeln!(w, "  cheapest compliant {p} = {v} (not bisected: an end or a sampled value)")?,
                }
            }
            writeln!(
                w,
                "  {} dB(A), cost {} per m",
                number::level(a.total_dba),
                a.cost_per_m.map_or_else(|| "–".to_string(), number::money)
            )?;
        }
        None => writeln!(w, "  no value in the range meets the limit")?,
    }
    if c.none_compliant > 0 && c.answer.is_some() {
        writeln!(w, "  {} of {} designs have no compliant value in the range", c.none_compliant, c.designs)?;
    }
    if let Some(warn) = &c.warning {
        writeln!(w, "  warning: {warn}")?;
    }
    Ok(())
}
