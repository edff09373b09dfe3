//! Every root counts in the picture too: divergence, unstable aerodynamic roots, onsets by kind,
//! the points where not every root is stable.

use super::geometry::*;
use super::*;

/// The centre of a marker path (the mean of its distinct corners) [px].
fn centre(node: roxmltree::Node) -> (f64, f64) {
    let mut points = path_points(node.attribute("d").unwrap_or_default());
    if points.len() > 1 && points.first() == points.last() {
        points.pop();
    }
    let n = points.len() as f64;
    let (sx, sy) = points
        .iter()
        .fold((0.0, 0.0), |(a, b), p| (a + p.0, b + p.1));
    (sx / n, sy / n)
}

fn inside(panel: &PanelBox, (x, y): (f64, f64)) -> bool {
    x >= panel.left - 0.5
        && x <= panel.right + 0.5
        && y >= panel.top - 0.5
        && y <= panel.bottom + 0.5
}

fn hp1() -> &'static (FlutterSweepOutput, String) {
    static CELL: OnceLock<(FlutterSweepOutput, String)> = OnceLock::new();
    CELL.get_or_init(|| sweep_and_svg(example("typical-section-hp1.json")))
}

/// HP-1 diverges at sqrt(8) = 2.83 m/s under both models: each divergence onset has a marker of
/// its own kind at frequency 0 in the frequency panel and at ζ = 0 in the damping panel, a label
/// "divergence … 2.83 m/s", and a colour unlike the flutter marker's.
#[test]
fn hp1_divergence_onsets_are_marked_as_divergence_at_zero_frequency() {
    let (sweep, svg) = hp1();
    let doc = roxmltree::Document::parse(svg).expect("XML");
    let divergences: Vec<_> = sweep
        .onsets
        .iter()
        .filter(|o| o.kind == InstabilityKind::Divergence)
        .collect();
    assert_eq!(divergences.len(), 2, "HP-1 diverges under both models");
    let markers = |kind: &str| -> Vec<roxmltree::Node> {
        doc.descendants()
            .filter(|n| {
                n.attribute("class") == Some("onset") && n.attribute("data-kind") == Some(kind)
            })
            .collect()
    };
    let divergence_markers = markers("divergence");
    // Two panels per onset and one key entry.
    assert_eq!(divergence_markers.len(), 2 * divergences.len() + 1);
    let flutter_fill = markers("flutter")[0].attribute("fill");
    assert_ne!(
        divergence_markers[0].attribute("fill"),
        flutter_fill,
        "same colour as flutter"
    );
    for (c, model) in sweep.plotted_results().into_iter().enumerate() {
        let frequency = panels(&doc, &format!("sweep-frequency-{c}")).remove(0);
        let damping = panels(&doc, &format!("sweep-damping-{c}")).remove(0);
        let in_frequency: Vec<_> = divergence_markers
            .iter()
            .map(|m| centre(*m))
            .filter(|&p| inside(&frequency, p))
            .collect();
        let in_damping: Vec<_> = divergence_markers
            .iter()
            .map(|m| centre(*m))
            .filter(|&p| inside(&damping, p))
            .collect();
        assert_eq!(
            in_frequency.len(),
            1,
            "{}: one divergence marker in the frequency panel",
            model.label
        );
        assert_eq!(
            in_damping.len(),
            1,
            "{}: one in the damping panel",
            model.label
        );
        assert!(
            (in_frequency[0].1 - frequency.py(0.0)).abs() < 0.5,
            "{}: divergence drawn at {} Hz, not 0",
            model.label,
            frequency.value_at(in_frequency[0].1)
        );
        assert!(
            (in_damping[0].1 - damping.py(0.0)).abs() < 0.5,
            "{}: divergence drawn at ζ = {}, not 0",
            model.label,
            damping.value_at(in_damping[0].1)
        );
    }
    let labels = texts(svg);
    for o in &divergences {
        let label = format!("divergence {} {:.2} m/s", o.coupled_with, o.value);
        assert!(labels.contains(&label), "no label {label:?} in {labels:?}");
    }
}

/// Every unstable aerodynamic root of the sweep (HP-1 under Wagner: the real root past
/// divergence, filed among the aerodynamic roots) is drawn in both panels of its model, at
/// frequency 0 when it is real; and every point where not all roots are stable is tinted.
#[test]
fn hp1_unstable_aero_roots_and_unstable_points_are_drawn() {
    let (sweep, svg) = hp1();
    let doc = roxmltree::Document::parse(svg).expect("XML");
    let unstable: usize = sweep
        .results
        .iter()
        .flat_map(|m| m.points.iter().flat_map(|p| p.aerodynamic_roots.iter()))
        .filter(|r| r.unstable)
        .count();
    assert!(
        unstable > 0,
        "HP-1's Wagner sweep has an unstable real root past 2.83 m/s"
    );
    assert!(
        sweep
            .results
            .iter()
            .flat_map(|m| m.points.iter().flat_map(|p| p.aerodynamic_roots.iter()))
            .filter(|r| r.unstable)
            .all(|r| r.eigenvalue_real > 0.0),
        "an unstable root has Re s > 0"
    );
    let markers: Vec<_> = doc
        .descendants()
        .filter(|n| n.attribute("class") == Some("unstable-root"))
        .collect();
    assert_eq!(
        markers.len(),
        2 * unstable,
        "one marker per root in each of two panels"
    );
    for (c, model) in sweep.plotted_results().into_iter().enumerate() {
        let frequency = panels(&doc, &format!("sweep-frequency-{c}")).remove(0);
        let real_roots = model
            .points
            .iter()
            .flat_map(|p| p.aerodynamic_roots.iter())
            .filter(|r| r.unstable && r.eigenvalue_imag == 0.0)
            .count();
        let at_zero = markers
            .iter()
            .map(|m| centre(*m))
            .filter(|&p| inside(&frequency, p) && (p.1 - frequency.py(0.0)).abs() < 0.5)
            .count();
        assert_eq!(
            at_zero, real_roots,
            "{}: real unstable roots at frequency 0",
            model.label
        );
        // The tint: it covers every point that is not all stable, and no other point.
        let damping = panels(&doc, &format!("sweep-damping-{c}")).remove(0);
        let xs: Vec<f64> = model.points.iter().map(|p| p.value).collect();
        let (x_lo, x_hi) = (xs[0], xs[xs.len() - 1]);
        for panel in [&frequency, &damping] {
            let spans: Vec<(f64, f64)> = doc
                .descendants()
                .filter(|n| n.has_tag_name("rect") && n.attribute("class") == Some("unstable-span"))
                .filter(|n| {
                    let (x, y) = (number(*n, "x"), number(*n, "y"));
                    x >= panel.left - 0.01 && x <= panel.right && (y - panel.top).abs() < 0.01
                })
                .map(|n| (number(n, "x"), number(n, "x") + number(n, "width")))
                .collect();
            for p in &model.points {
                let px = panel.left + (p.value - x_lo) / (x_hi - x_lo) * (panel.right - panel.left);
                let tinted = spans.iter().any(|&(a, b)| px >= a - 0.01 && px <= b + 0.01);
                assert_eq!(
                    tinted, !p.all_stable,
                    "{}: the point at {} m/s (all stable: {}) in {}",
                    model.label, p.value, p.all_stable, panel.id
                );
            }
        }
    }
}

/// An aerodynamic root that goes unstable is an onset of its own kind: its marker and its
/// label ("aero root …") differ from flutter's and divergence's. No shipped example has one,
/// so the HP-1 sweep is given one (a copy of its Wagner flutter onset, re-kinded).
#[test]
fn an_aerodynamic_onset_has_the_aero_root_marker_and_label() {
    let (sweep, _) = hp1();
    let mut sweep = sweep.clone();
    let mut aero = sweep
        .onsets
        .iter()
        .find(|o| o.aero_model.name() == "wagner" && o.kind == InstabilityKind::Flutter)
        .expect("a Wagner flutter onset")
        .clone();
    aero.kind = InstabilityKind::Aerodynamic;
    aero.value = 1.5;
    sweep.onsets.push(aero);
    let svg = rotorflutter::plot::render_svg(&AnalysisOutput::FlutterSweep(Box::new(sweep)));
    check_well_formed(&svg);
    let doc = roxmltree::Document::parse(&svg).expect("XML");
    let fills = |kind: &str| -> Vec<String> {
        doc.descendants()
            .filter(|n| {
                n.attribute("class") == Some("onset") && n.attribute("data-kind") == Some(kind)
            })
            .map(|n| n.attribute("fill").unwrap_or_default().to_string())
            .collect()
    };
    let aero_fills = fills("aerodynamic");
    assert_eq!(aero_fills.len(), 2 + 1, "two panels and the key");
    for other in ["flutter", "divergence"] {
        assert!(
            !fills(other).contains(&aero_fills[0]),
            "aero root marker coloured like {other}"
        );
    }
    assert!(
        texts(&svg).iter().any(|t| t == "aero root 1.50 m/s"),
        "no aero root label in {:?}",
        texts(&svg)
    );
}

/// A rotor's picture draws each model at the inter-blade phase index that goes
/// unstable first and names it, in the column's caption and in the first-onset summary.
#[test]
fn seven_ad_like_picture_names_the_index_that_goes_unstable_first() {
    let (sweep, svg) = seven_ad();
    let texts = texts(svg);
    for (model, first) in sweep.plotted_results().into_iter().zip(&sweep.first_onsets) {
        assert_eq!(model.aero_model, first.aero_model);
        let phase = first
            .blade_phase
            .as_ref()
            .expect("a rotor onset has its index");
        assert_eq!(model.blade_phase.as_ref(), Some(phase));
        // Indices tied with it (the same system) are named after it.
        let tied: Vec<String> = first
            .tied_blade_phases
            .iter()
            .map(|p| format!("{} {}", p.index, p.name))
            .collect();
        let suffix = if tied.is_empty() {
            String::new()
        } else {
            format!(", tied with n = {}", tied.join(", "))
        };
        let caption = format!(
            "{} ({}), n = {} {}{suffix}",
            model.label,
            model.aero_model.name(),
            phase.index,
            phase.name
        );
        // The caption may take two lines.
        let shown = texts.contains(&caption)
            || texts
                .windows(2)
                .any(|w| format!("{} {}", w[0], w[1]) == caption);
        assert!(shown, "no caption {caption:?} in {texts:?}");
        let all: Vec<String> = std::iter::once(format!("{} {}", phase.index, phase.name))
            .chain(tied)
            .collect();
        let named = format!("(n = {})", all.join(", "));
        // The summary may be wrapped over several lines, below the title.
        let summary = texts
            .iter()
            .skip_while(|t| !t.starts_with("First onset"))
            .take_while(|t| !t.starts_with(model.label) || t.starts_with("First onset"))
            .cloned()
            .collect::<Vec<_>>()
            .join(" ");
        assert!(
            summary.contains(&named),
            "the summary names {named}: {texts:?}"
        );
    }
}
