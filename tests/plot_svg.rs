//! The SVG pictures of `rotorflutter::plot::render_svg`, for every analysis kind: well-formed
//! XML, lines drawn, onsets marked where (and only where) the sweep has them, low-confidence
//! joins flagged, the rotor references (100 % nominal, n/rev) present; and `run --svg` writes it.

mod common;

use common::example;

use std::process::Command;

use rotorflutter::analysis::{AnalysisDocument, AnalysisOutput, with_silent_control};
use serde_json::Value;

fn run(document: Value) -> AnalysisOutput {
    let document = AnalysisDocument::from_value(document).expect("valid document");
    with_silent_control(|c| document.run(c)).expect("analysis runs")
}

/// Parses the picture and checks what every picture must have: an `svg` root with a size, and
/// for every `path` a non-empty `d`; returns the number of drawn lines (paths with a segment).
fn check_well_formed(svg: &str) -> usize {
    let doc = roxmltree::Document::parse(svg).unwrap_or_else(|e| panic!("not XML: {e}"));
    let root = doc.root_element();
    assert_eq!(root.tag_name().name(), "svg");
    assert_eq!(
        root.tag_name().namespace(),
        Some("http://www.w3.org/2000/svg")
    );
    for attribute in ["width", "height", "viewBox"] {
        assert!(
            root.attribute(attribute).is_some(),
            "svg without {attribute}"
        );
    }
    let paths: Vec<_> = doc
        .descendants()
        .filter(|n| n.has_tag_name("path"))
        .collect();
    for p in &paths {
        let d = p.attribute("d").unwrap_or("");
        assert!(!d.is_empty(), "a path without data");
        assert!(
            !d.contains("NaN") && !d.contains("inf"),
            "non-finite path data: {d}"
        );
    }
    paths
        .iter()
        .filter(|p| p.attribute("d").is_some_and(|d| d.contains('L')))
        .count()
}

fn count_class(svg: &str, tag: &str, class: &str) -> usize {
    let doc = roxmltree::Document::parse(svg).expect("XML");
    doc.descendants()
        .filter(|n| n.has_tag_name(tag) && n.attribute("class") == Some(class))
        .count()
}

fn texts(svg: &str) -> Vec<String> {
    let doc = roxmltree::Document::parse(svg).expect("XML");
    doc.descendants()
        .filter(|n| n.has_tag_name("text"))
        .map(|n| n.text().unwrap_or("").to_string())
        .collect()
}

#[test]
fn hp1_sweep_marks_and_labels_its_onsets() {
    let output = run(example("typical-section-hp1.json"));
    let AnalysisOutput::FlutterSweep(sweep) = &output else {
        panic!("a flutter sweep");
    };
    assert!(!sweep.onsets.is_empty(), "HP-1 has onsets");
    let svg = rotorflutter::plot::render_svg(&output);
    // Two panels per model, one line per mode in each.
    let modes = sweep.results[0].points[0].modes.len();
    assert!(check_well_formed(&svg) >= 2 * sweep.results.len() * modes);
    // Each onset: one marker in the frequency panel, one in the damping panel, one label;
    // plus one in the symbol key for each kind of onset there is.
    let mut kinds: Vec<InstabilityKind> = sweep.onsets.iter().map(|o| o.kind).collect();
    kinds.dedup();
    kinds.sort_by_key(|k| *k as u8);
    kinds.dedup();
    assert_eq!(
        count_class(&svg, "path", "onset"),
        2 * sweep.onsets.len() + kinds.len()
    );
    assert_eq!(count_class(&svg, "text", "onset-label"), sweep.onsets.len());
    let wagner = sweep
        .onsets
        .iter()
        .find(|o| o.aero_model.name() == "wagner" && o.kind == InstabilityKind::Flutter)
        .expect("a Wagner flutter onset");
    // Three significant digits: 2.17 m/s.
    assert!((1.0..10.0).contains(&wagner.value));
    let label = format!("flutter {} {:.2} m/s", wagner.coupled_with, wagner.value);
    assert!(
        texts(&svg).iter().any(|t| t == &label),
        "no label {label:?} in {:?}",
        texts(&svg)
    );
    // Every low-confidence join is flagged in both panels of its model (all lie in range).
    let low: usize = sweep
        .results
        .iter()
        .flat_map(|m| m.points.iter().flat_map(|p| p.modes.iter()))
        .filter(|m| m.low_confidence)
        .count();
    assert!(
        low > 0,
        "the quasi-steady HP-1 sweep has low-confidence joins"
    );
    // In the damping panel, those the damping axis shows (it is scaled to the data near ζ = 0,
    // and a low-confidence join at a real root's ζ = ±1 lies beyond it).
    let doc = roxmltree::Document::parse(&svg).expect("XML");
    let damping = panels(&doc, "sweep-damping-").remove(0);
    let shown = sweep
        .results
        .iter()
        .flat_map(|m| m.points.iter().flat_map(|p| p.modes.iter()))
        .filter(|m| m.low_confidence)
        .filter(|m| m.damping_ratio >= damping.y_lo && m.damping_ratio <= damping.y_hi)
        .count();
    assert_eq!(count_class(&svg, "circle", "low-confidence"), low + shown);
}

#[test]
fn a_sweep_without_onset_draws_no_onset_marker() {
    let mut document = example("typical-section-hp1.json");
    // Below the quasi-steady onset at 0.94 m/s.
    document["sweep"] = serde_json::json!({ "unit": "m_s", "from": 0.5, "to": 0.8, "count": 7 });
    let output = run(document);
    let svg = rotorflutter::plot::render_svg(&output);
    check_well_formed(&svg);
    assert_eq!(count_class(&svg, "text", "onset-label"), 0);
    // Not even in the symbol key.
    assert_eq!(count_class(&svg, "path", "onset"), 0);
    assert!(texts(&svg).iter().any(|t| t.starts_with("No onset")));
}

#[test]
fn rotor_sweep_has_nominal_and_per_rev_lines_and_percent_onsets() {
    // The example's rotor, on a short sweep with one model to keep the test quick.
    let mut document = example("hingeless-rotor-flutter.json");
    document["sweep"] =
        serde_json::json!({ "unit": "percent_nominal", "from": 100.0, "to": 160.0, "count": 7 });
    document["aero_models"] = serde_json::json!(["wagner"]);
    let output = run(document);
    let AnalysisOutput::FlutterSweep(sweep) = &output else {
        panic!("a flutter sweep");
    };
    let svg = rotorflutter::plot::render_svg(&output);
    check_well_formed(&svg);
    let texts = texts(&svg);
    assert!(texts.iter().any(|t| t == "100 % nominal"));
    assert!(texts.iter().any(|t| t == "1/rev" || t == "2/rev"));
    assert!(texts.iter().any(|t| t == "rotor speed [% of nominal]"));
    assert!(texts.iter().any(|t| t == "frequency [per rev]"));
    let onset = sweep
        .onsets
        .first()
        .expect("the example rotor flutters below 160 %");
    let percent = onset
        .percent_nominal
        .expect("a rotor onset has a percentage");
    assert!(
        texts
            .iter()
            .any(|t| t.ends_with(&format!("{percent:.0} %")) && t.contains(&onset.coupled_with)),
        "no onset label at {percent:.0} % in {texts:?}"
    );
}

#[test]
fn campbell_diagram_has_a_line_per_mode_and_the_per_rev_lines() {
    let output = run(example("uniform-rotating-beam.json"));
    let AnalysisOutput::Modes(modes) = &output else {
        panic!("modes");
    };
    let svg = rotorflutter::plot::render_svg(&output);
    let lines = check_well_formed(&svg);
    let mode_count = modes.points[0].modes.len();
    // Mode lines, their leader lines, and the n/rev lines.
    assert!(lines > 2 * mode_count, "{lines} lines");
    let texts = texts(&svg);
    assert!(texts.iter().any(|t| t == "1/rev"));
    for m in &modes.points.last().expect("points").modes {
        assert!(texts.contains(&m.name), "no label for {}", m.name);
    }
}

#[test]
fn frequency_response_draws_models_solid_and_references_dashed() {
    let output = run(example("seed-figure12.json"));
    let AnalysisOutput::FrequencyResponse(response) = &output else {
        panic!("frequency response");
    };
    let svg = rotorflutter::plot::render_svg(&output);
    check_well_formed(&svg);
    let doc = roxmltree::Document::parse(&svg).expect("XML");
    let dashed_curves = doc
        .descendants()
        .filter(|n| {
            n.has_tag_name("path")
                && n.attribute("stroke-dasharray").is_some()
                && n.attribute("d")
                    .is_some_and(|d| d.matches('L').count() > 10)
        })
        .count();
    let references = response
        .curves
        .iter()
        .filter(|c| c.name == "theodorsen" || c.name == "loewy")
        .count();
    assert!(references >= 2, "Figure 12 has Theodorsen and Loewy");
    // Amplitude and phase of each reference.
    assert_eq!(dashed_curves, 2 * references);
    let texts = texts(&svg);
    for c in &response.curves {
        assert!(texts.contains(&c.label), "no label for {}", c.label);
    }
}

#[test]
fn pitch_step_draws_effective_angle_and_pitch() {
    let output = run(example("seed-figure11-rotor.json"));
    let svg = rotorflutter::plot::render_svg(&output);
    assert!(check_well_formed(&svg) >= 2);
    let texts = texts(&svg);
    assert!(texts.iter().any(|t| t == "α_eff"));
    assert!(texts.iter().any(|t| t == "pitch θ"));
}

#[test]
fn run_writes_the_picture_with_svg() {
    let dir = tempfile::tempdir().expect("temp dir");
    let out = dir.path().join("hp1.svg");
    let status = Command::new(env!("CARGO_BIN_EXE_rotorflutter"))
        .current_dir(env!("CARGO_MANIFEST_DIR"))
        .args(["run", "--csv", "--svg"])
        .arg(&out)
        .arg("examples/typical-section-hp1.json")
        .output()
        .expect("rotorflutter runs");
    assert!(
        status.status.success(),
        "{}",
        String::from_utf8_lossy(&status.stderr)
    );
    assert!(String::from_utf8_lossy(&status.stdout).starts_with("aero_model,"));
    let svg = std::fs::read_to_string(&out).expect("the picture was written");
    check_well_formed(&svg);
    assert!(count_class(&svg, "path", "onset") > 1);
}

// ---------------------------------------------------------------------------------------------
// The geometry of the flutter-sweep picture: every line inside its panel or visibly marked
// where it leaves the scale, every end label at its own line, axes chosen from the data. The panels and their scales are read back from the SVG itself (clip rectangles and
// tick labels), so these checks hold for any way of drawing that shows the same thing.
// ---------------------------------------------------------------------------------------------

use std::sync::OnceLock;

use rotorflutter::aeroelastic::classification::InstabilityKind;
use rotorflutter::analysis::flutter_sweep::FlutterSweepOutput;

/// The shipped 7ad-like example, as shipped (40–200 %, three models): computed once, shared.
fn seven_ad() -> &'static (FlutterSweepOutput, String) {
    static CELL: OnceLock<(FlutterSweepOutput, String)> = OnceLock::new();
    CELL.get_or_init(|| sweep_and_svg(example("7ad-like.json")))
}

fn sweep_and_svg(mut document: Value) -> (FlutterSweepOutput, String) {
    // the picture does not draw the discretisation check: skipping it halves the test's time
    document["discretisation_check"] = false.into();
    let output = run(document);
    let svg = rotorflutter::plot::render_svg(&output);
    let AnalysisOutput::FlutterSweep(sweep) = output else {
        panic!("a flutter sweep");
    };
    (*sweep, svg)
}

/// A panel of the picture as the SVG shows it: its rectangle [px] and its y scale, recovered
/// from two of its tick labels (each drawn 4 px below its tick).
#[derive(Debug, Clone)]
struct PanelBox {
    id: String,
    left: f64,
    top: f64,
    right: f64,
    bottom: f64,
    y_lo: f64,
    y_hi: f64,
}

impl PanelBox {
    /// The data value at pixel row `py`.
    fn value_at(&self, py: f64) -> f64 {
        self.y_lo + (self.bottom - py) / (self.bottom - self.top) * (self.y_hi - self.y_lo)
    }

    fn py(&self, value: f64) -> f64 {
        self.bottom - (value - self.y_lo) / (self.y_hi - self.y_lo) * (self.bottom - self.top)
    }
}

fn number(node: roxmltree::Node, attribute: &str) -> f64 {
    node.attribute(attribute)
        .and_then(|v| v.parse().ok())
        .unwrap_or(f64::NAN)
}

/// The panels whose clip-path id starts with `prefix`, with their y scales.
fn panels(doc: &roxmltree::Document, prefix: &str) -> Vec<PanelBox> {
    let tick_labels: Vec<(f64, f64, f64)> = doc
        .descendants()
        .filter(|n| n.has_tag_name("text") && n.attribute("text-anchor") == Some("end"))
        .filter_map(|n| {
            let value: f64 = n.text()?.replace('\u{2212}', "-").parse().ok()?;
            Some((number(n, "x"), number(n, "y"), value))
        })
        .collect();
    doc.descendants()
        .filter(|n| n.has_tag_name("clipPath"))
        .filter(|n| n.attribute("id").is_some_and(|id| id.starts_with(prefix)))
        .map(|clip| {
            let rect = clip
                .children()
                .find(|c| c.has_tag_name("rect"))
                .expect("a clip rectangle");
            let (left, top) = (number(rect, "x"), number(rect, "y"));
            let (right, bottom) = (left + number(rect, "width"), top + number(rect, "height"));
            let ticks: Vec<(f64, f64)> = tick_labels
                .iter()
                .filter(|(x, y, _)| {
                    (x - (left - 6.0)).abs() < 0.01 && *y >= top - 1.0 && *y <= bottom + 5.0
                })
                .map(|&(_, y, v)| (y - 4.0, v))
                .collect();
            assert!(
                ticks.len() >= 2,
                "panel at {left},{top} has fewer than two tick labels"
            );
            let (first, last) = (ticks[0], ticks[ticks.len() - 1]);
            let per_px = (last.1 - first.1) / (last.0 - first.0);
            PanelBox {
                id: clip.attribute("id").unwrap_or_default().to_string(),
                left,
                top,
                right,
                bottom,
                y_lo: first.1 + (bottom - first.0) * per_px,
                y_hi: first.1 + (top - first.0) * per_px,
            }
        })
        .collect()
}

/// The points of a path's data ("M x y L x y M …"), in order.
fn path_points(d: &str) -> Vec<(f64, f64)> {
    let numbers: Vec<f64> = d
        .split([' ', 'M', 'L', ','])
        .filter(|t| !t.is_empty())
        .filter_map(|t| t.parse().ok())
        .collect();
    numbers.chunks_exact(2).map(|c| (c[0], c[1])).collect()
}

/// A line drawn in a panel: its mode's name where the picture gives it (`data-label`), its
/// colour and its points [px].
struct Track {
    label: Option<String>,
    colour: String,
    points: Vec<(f64, f64)>,
}

/// The lines drawn in a panel (the paths in the group clipped to it, markers left out).
fn tracks(doc: &roxmltree::Document, panel: &PanelBox) -> Vec<Track> {
    let clip = format!("url(#{})", panel.id);
    doc.descendants()
        .filter(|g| g.has_tag_name("g") && g.attribute("clip-path") == Some(clip.as_str()))
        .flat_map(|g| g.descendants().filter(|n| n.has_tag_name("path")))
        .filter(|p| p.attribute("class").is_none_or(|c| c == "track"))
        .map(|p| Track {
            label: p.attribute("data-label").map(str::to_string),
            colour: p.attribute("stroke").unwrap_or_default().to_string(),
            points: path_points(p.attribute("d").unwrap_or_default()),
        })
        .collect()
}

/// The modes' values in a model's points (`None` where the mode is absent), by mode name.
fn mode_values(
    sweep: &FlutterSweepOutput,
    model: usize,
    value: impl Fn(&rotorflutter::analysis::flutter_sweep::ModeRecord) -> f64,
) -> Vec<(String, Vec<f64>)> {
    let mut out: Vec<(String, Vec<f64>)> = Vec::new();
    for p in &sweep.plotted_results()[model].points {
        for m in &p.modes {
            match out.iter_mut().find(|(n, _)| *n == m.name) {
                Some((_, v)) => v.push(value(m)),
                None => out.push((m.name.clone(), vec![value(m)])),
            }
        }
    }
    out
}

/// Every drawn point of every line lies in its panel's rectangle; a damping value beyond the
/// damping axis is marked where its line leaves the scale; no damping below 0.2 (where flutter
/// is decided) and no onset is beyond the axis.
fn assert_tracks_inside_or_marked(sweep: &FlutterSweepOutput, svg: &str, case: &str) {
    let doc = roxmltree::Document::parse(svg).expect("XML");
    let all = panels(&doc, "sweep-");
    assert_eq!(
        all.len(),
        2 * sweep.plotted_results().len(),
        "{case}: two panels per model"
    );
    for panel in &all {
        let lines = tracks(&doc, panel);
        assert!(!lines.is_empty(), "{case}: no lines in {}", panel.id);
        for Track {
            label,
            colour,
            points,
        } in &lines
        {
            for &(x, y) in points {
                assert!(
                    x >= panel.left - 0.02
                        && x <= panel.right + 0.02
                        && y >= panel.top - 0.02
                        && y <= panel.bottom + 0.02,
                    "{case}: line {label:?} ({colour}) of {} drawn at ({x}, {y}), outside \
                     [{}, {}] x [{}, {}]",
                    panel.id,
                    panel.left,
                    panel.right,
                    panel.top,
                    panel.bottom
                );
            }
        }
    }
    for (c, model) in sweep.plotted_results().into_iter().enumerate() {
        let damping = all
            .iter()
            .find(|p| p.id == format!("sweep-damping-{c}"))
            .expect("a damping panel per model");
        let clip = format!("url(#{})", damping.id);
        let marked: Vec<String> = doc
            .descendants()
            .filter(|g| g.has_tag_name("g") && g.attribute("clip-path") == Some(clip.as_str()))
            .flat_map(|g| g.descendants())
            .filter(|n| n.attribute("class") == Some("clipped"))
            .filter_map(|n| n.attribute("data-label").map(str::to_string))
            .collect();
        let tolerance = 1e-3 * (damping.y_hi - damping.y_lo);
        for (name, values) in mode_values(sweep, c, |m| m.damping_ratio) {
            let beyond = values
                .iter()
                .any(|&z| z > damping.y_hi + tolerance || z < damping.y_lo - tolerance);
            assert!(
                !beyond || marked.contains(&name),
                "{case}: {name}'s damping leaves [{:.3}, {:.3}] in {} ({}) without a mark",
                damping.y_lo,
                damping.y_hi,
                damping.id,
                model.label
            );
        }
        // The axis is symmetric about ζ = 0 and scaled to the data there: it shows the onsets'
        // threshold and most of the damping values, and spans no more than it needs to.
        assert!(
            (damping.y_lo + damping.y_hi).abs() <= tolerance && damping.y_hi > 0.0,
            "{case}: damping axis [{:.3}, {:.3}] not symmetric about 0",
            damping.y_lo,
            damping.y_hi
        );
        let values: Vec<f64> = mode_values(sweep, c, |m| m.damping_ratio)
            .into_iter()
            .flat_map(|(_, v)| v)
            .filter(|z| z.is_finite())
            .collect();
        let inside = values
            .iter()
            .filter(|&&z| z >= damping.y_lo - tolerance && z <= damping.y_hi + tolerance)
            .count();
        assert!(
            2 * inside >= values.len(),
            "{case}: only {inside} of {} damping values inside [{:.3}, {:.3}]",
            values.len(),
            damping.y_lo,
            damping.y_hi
        );
        for o in sweep
            .onsets
            .iter()
            .filter(|o| o.aero_model == model.aero_model)
        {
            assert!(
                o.damping_threshold.abs() <= damping.y_hi,
                "{case}: the threshold {} is off the damping axis",
                o.damping_threshold
            );
        }
    }
}

/// Each end label sits at the height of its line's end, unless labels would overlap; then the
/// crowded labels move as a block no further than the overlap requires (the block's mean move
/// is zero unless it is held at the panel's top or bottom), and a leader joins each moved label
/// to its line.
fn assert_end_labels_at_their_lines(svg: &str, case: &str) {
    let doc = roxmltree::Document::parse(svg).expect("XML");
    let leaders: Vec<Vec<(f64, f64)>> = doc
        .descendants()
        .filter(|n| n.has_tag_name("path"))
        .map(|n| path_points(n.attribute("d").unwrap_or_default()))
        .collect();
    for panel in panels(&doc, "sweep-") {
        let lines = tracks(&doc, &panel);
        // The labels in the gutter right of the panel: marked as end labels where the picture
        // says so, else those in its first column (8 px right of the panel).
        let marked = doc
            .descendants()
            .any(|n| n.attribute("class") == Some("end-label"));
        // (column x, name, row the label is centred on, row of its line's end)
        let mut labels: Vec<(f64, String, f64, f64)> = Vec::new();
        for text in doc.descendants().filter(|n| {
            let x = number(*n, "x");
            n.has_tag_name("text")
                && if marked {
                    n.attribute("class") == Some("end-label")
                        && x > panel.right
                        && x < panel.right + 100.0
                } else {
                    (x - (panel.right + 8.0)).abs() < 0.01
                }
                && number(*n, "y") > panel.top - 1.0
                && number(*n, "y") < panel.bottom + 8.0
        }) {
            let label_x = number(text, "x");
            let content = text.text().unwrap_or_default();
            let name = content
                .trim_end_matches([' ', '\u{2191}', '\u{2193}'])
                .to_string();
            let colour = text.attribute("fill").unwrap_or_default();
            // By name where the picture gives it, else by colour when that is unambiguous.
            let by_name: Vec<_> = lines
                .iter()
                .filter(|l| l.label.as_deref() == Some(name.as_str()))
                .collect();
            let candidates = if by_name.is_empty() {
                lines.iter().filter(|l| l.colour == colour).collect()
            } else {
                by_name
            };
            let row = number(text, "y") - 4.0;
            // A line that ends off the scale has its end held at the edge it left by.
            let (end, end_y) = if content.ends_with('\u{2191}') {
                (None, panel.top)
            } else if content.ends_with('\u{2193}') {
                (None, panel.bottom)
            } else if candidates.len() == 1
                && let Some(&last) = candidates[0].points.last()
            {
                (Some(last), last.1)
            } else {
                // A repeated colour: this label cannot be told from the picture alone.
                continue;
            };
            let moved = (row - end_y).abs() > 3.0;
            if moved {
                assert!(
                    leaders.iter().any(|p| {
                        p.first().is_some_and(|a| {
                            (a.1 - end_y).abs() < 1.0 && end.is_none_or(|e| (a.0 - e.0).abs() < 1.0)
                        }) && p.last().is_some_and(|b| {
                            (b.0 - (label_x - 2.0)).abs() < 1.0 && (b.1 - row).abs() < 1.0
                        })
                    }),
                    "{case}: label {name} in {} moved {:.1} px from its line with no leader",
                    panel.id,
                    row - end_y
                );
            }
            labels.push((label_x, name, row, end_y));
        }
        assert!(
            !labels.is_empty(),
            "{case}: no end labels found in {}",
            panel.id
        );
        let mut columns: Vec<f64> = labels.iter().map(|l| l.0).collect();
        columns.sort_by(f64::total_cmp);
        columns.dedup();
        for column in columns {
            let mut labels: Vec<(String, f64, f64)> = labels
                .iter()
                .filter(|l| l.0 == column)
                .map(|l| (l.1.clone(), l.2, l.3))
                .collect();
            labels.sort_by(|a, b| a.1.total_cmp(&b.1));
            // Blocks of labels packed at the label spacing (13 px, less only when crowded).
            let mut start = 0;
            for k in 1..=labels.len() {
                if k < labels.len() && labels[k].1 - labels[k - 1].1 <= 13.5 {
                    continue;
                }
                let block = &labels[start..k];
                let held =
                    block[0].1 <= panel.top + 4.5 || block[block.len() - 1].1 >= panel.bottom - 2.5;
                let mean: f64 =
                    block.iter().map(|(_, row, end)| row - end).sum::<f64>() / block.len() as f64;
                assert!(
                    held || mean.abs() <= 1.0,
                    "{case}: labels {:?} in {} moved by {mean:.1} px on average, more than \
                     their overlap requires (row − line end: {:?})",
                    block.iter().map(|b| b.0.as_str()).collect::<Vec<_>>(),
                    panel.id,
                    block
                        .iter()
                        .map(|b| (b.1 - b.2).round())
                        .collect::<Vec<_>>()
                );
                start = k;
            }
        }
    }
}

/// The frequency axis starts at 0 (divergence and real roots live there), covers every tracked
/// mode at the speeds that matter (from the nominal speed, the first onset or the middle of the
/// sweep, whichever is lowest) and ends no higher than 1.5 times the highest of them.
fn assert_frequency_axis_spreads_the_modes(sweep: &FlutterSweepOutput, svg: &str, case: &str) {
    let doc = roxmltree::Document::parse(svg).expect("XML");
    let rotor = sweep.nominal_rotor_speed_rad_s.is_some();
    let x = |p: &rotorflutter::analysis::flutter_sweep::PointRecord| {
        if rotor {
            p.percent_nominal.unwrap_or(f64::NAN)
        } else {
            p.value
        }
    };
    let xs: Vec<f64> = sweep
        .plotted_results()
        .into_iter()
        .flat_map(|m| m.points.iter().map(x))
        .collect();
    let (x_lo, x_hi) = xs
        .iter()
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), &v| {
            (a.min(v), b.max(v))
        });
    let first_onset = sweep
        .onsets
        .iter()
        .map(|o| {
            if rotor {
                o.percent_nominal.unwrap_or(f64::NAN)
            } else {
                o.value
            }
        })
        .fold(f64::INFINITY, f64::min);
    let reference = if rotor {
        100.0_f64
            .min(0.5 * (x_lo + x_hi))
            .min(first_onset)
            .max(x_lo)
    } else {
        x_lo
    };
    let frequencies: Vec<f64> = sweep
        .plotted_results()
        .into_iter()
        .flat_map(|m| m.points.iter())
        .filter(|p| x(p) >= reference)
        .flat_map(|p| p.modes.iter())
        .map(|m| {
            if rotor {
                m.frequency_per_rev.unwrap_or(f64::NAN)
            } else {
                m.frequency_hz
            }
        })
        .filter(|f| f.is_finite())
        .collect();
    let top = frequencies.iter().copied().fold(0.0, f64::max);
    for panel in panels(&doc, "sweep-frequency-") {
        assert!(
            panel.y_lo.abs() < 1e-9,
            "{case}: frequency axis from {}",
            panel.y_lo
        );
        assert!(
            panel.y_hi >= top,
            "{case}: axis to {} cuts the modes (up to {top})",
            panel.y_hi
        );
        assert!(
            panel.y_hi <= 1.5 * top,
            "{case}: frequency axis to {} for modes up to {top:.2} from {reference:.0}: the \
             modes are squeezed into {:.0} % of the panel",
            panel.y_hi,
            100.0 * top / panel.y_hi
        );
    }
}

#[test]
fn seven_ad_like_keeps_every_track_inside_its_panel_or_marks_it_clipped() {
    let (sweep, svg) = seven_ad();
    assert_tracks_inside_or_marked(sweep, svg, "7ad-like");
}

#[test]
fn seven_ad_like_end_labels_sit_at_their_own_lines() {
    let (sweep, svg) = seven_ad();
    assert_end_labels_at_their_lines(svg, "7ad-like");
    // L2 ends at ζ = +0.026 and was labelled near ζ = −0.03 (a 38 px move in
    // one column). Five lines end within 9 px there, so two columns still move the outer ones
    // by about 8 px; the label stays within 10 px of its line's end in every damping panel.
    let doc = roxmltree::Document::parse(svg).expect("XML");
    for (c, model) in sweep.plotted_results().into_iter().enumerate() {
        let damping = panels(&doc, &format!("sweep-damping-{c}")).remove(0);
        let end = model
            .points
            .last()
            .and_then(|p| p.modes.iter().find(|m| m.name == "L2"))
            .expect("L2 at the last point")
            .damping_ratio;
        let label = doc
            .descendants()
            .find(|n| {
                n.has_tag_name("text")
                    && n.text() == Some("L2")
                    && number(*n, "x") > damping.right
                    && number(*n, "x") < damping.right + 100.0
                    && number(*n, "y") > damping.top
                    && number(*n, "y") < damping.bottom + 8.0
            })
            .expect("an L2 label by the damping panel");
        let row = number(label, "y") - 4.0;
        assert!(
            (row - damping.py(end)).abs() <= 10.0,
            "{}: L2 (ζ = {end:.3}) labelled at ζ = {:.3}",
            model.label,
            damping.value_at(row)
        );
    }
}

#[test]
fn seven_ad_like_frequency_axis_spreads_its_modes() {
    let (sweep, svg) = seven_ad();
    assert_frequency_axis_spreads_the_modes(sweep, svg, "7ad-like");
}

/// The other shipped sweeps, rotor and airstream: the same three properties.
#[test]
fn shipped_sweeps_keep_tracks_labels_and_frequency_axis_right() {
    for name in [
        "hingeless-rotor-flutter.json",
        "goland-wing.json",
        "typical-section-hp1.json",
    ] {
        let (sweep, svg) = sweep_and_svg(example(name));
        check_well_formed(&svg);
        assert_tracks_inside_or_marked(&sweep, &svg, name);
        assert_end_labels_at_their_lines(&svg, name);
        assert_frequency_axis_spreads_the_modes(&sweep, &svg, name);
    }
}

// ---------------------------------------------------------------------------------------------
// Every root counts in the picture too: divergence, unstable aerodynamic roots, onsets by kind,
// the points where not every root is stable.
// ---------------------------------------------------------------------------------------------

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

// ---------------------------------------------------------------------------------------------
// Every shipped example's picture in two real renderers. resvg lays the text out with the
// system's fonts (usvg's text bounding boxes): no two texts overlap, every text lies inside the
// canvas, and every text shows its own ink in the rendered pixels (a halo painted over its
// letters would leave none). rsvg-convert (librsvg, Debian's `librsvg2-bin`) renders every
// picture too, and the same texts show their ink there; where it is not installed that part
// says so and is skipped.
// ---------------------------------------------------------------------------------------------

use resvg::{tiny_skia, usvg};

/// The sweep and fan-plot examples as shipped, each made quick where it is slow (fewer sweep
/// points, no discretisation check, which the picture does not draw); the pictures come from the
/// real analysis and plotting code. Computed once, in parallel, shared by the renderer tests.
/// `ROTORFLUTTER_PICTURES_AS_SHIPPED=1` keeps every document as shipped (minutes, not seconds).
fn example_pictures() -> &'static Vec<(String, String)> {
    static CELL: OnceLock<Vec<(String, String)>> = OnceLock::new();
    CELL.get_or_init(|| {
        let dir = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("examples");
        let mut names: Vec<String> = std::fs::read_dir(&dir)
            .expect("examples/")
            .filter_map(|e| e.ok())
            .map(|e| e.file_name().to_string_lossy().into_owned())
            .filter(|n| n.ends_with(".json"))
            .collect();
        names.sort();
        let as_shipped = std::env::var_os("ROTORFLUTTER_PICTURES_AS_SHIPPED").is_some();
        let documents: Vec<(String, Value)> = names
            .into_iter()
            .filter_map(|name| {
                let mut document = example(&name);
                match document["analysis"].as_str() {
                    Some("flutter_sweep") if as_shipped => {}
                    Some("flutter_sweep") => {
                        document["discretisation_check"] = false.into();
                        if document["sweep"]["count"].as_u64().is_some_and(|n| n > 17) {
                            document["sweep"]["count"] = 17.into();
                        }
                    }
                    // The fan plots, and the section pictures (quick already).
                    Some("modes" | "frequency_response" | "pitch_step") => {}
                    _ => return None,
                }
                Some((name, document))
            })
            .collect();
        assert!(documents.len() >= 10, "{} pictures", documents.len());
        let pictures: Vec<(String, String)> = std::thread::scope(|scope| {
            let jobs: Vec<_> = documents
                .into_iter()
                .map(|(name, document)| {
                    scope.spawn(move || {
                        let svg = rotorflutter::plot::render_svg(&run(document));
                        (name, svg)
                    })
                })
                .collect();
            jobs.into_iter()
                .map(|j| j.join().expect("an example runs"))
                .collect()
        });
        if let Ok(dir) = std::env::var("ROTORFLUTTER_PICTURES_DIR") {
            for (name, svg) in &pictures {
                let path = std::path::Path::new(&dir).join(name.replace(".json", ".svg"));
                std::fs::write(&path, svg).expect("writes the picture");
            }
        }
        pictures
    })
}

/// The fonts of the system, loaded once: without them usvg draws no text at all, and a test of
/// text boxes would pass on nothing.
fn render_options() -> &'static usvg::Options<'static> {
    static CELL: OnceLock<usvg::Options<'static>> = OnceLock::new();
    CELL.get_or_init(|| {
        let mut options = usvg::Options::default();
        options.fontdb_mut().load_system_fonts();
        assert!(
            options
                .fontdb
                .faces()
                .any(|f| f.families.iter().any(|(name, _)| name == "DejaVu Sans")),
            "DejaVu Sans is not installed (Debian: fonts-dejavu-core): the pictures name it first"
        );
        options
    })
}

/// A text as the renderer laid it out: its characters, its box on the canvas [px] and its fill.
#[derive(Debug)]
struct LaidText {
    text: String,
    left: f32,
    top: f32,
    right: f32,
    bottom: f32,
    fill: (u8, u8, u8),
}

/// Every visible text of the tree, in document order (a halo, white on white, is not text to read).
fn laid_texts(group: &usvg::Group, out: &mut Vec<LaidText>) {
    for node in group.children() {
        match node {
            usvg::Node::Group(g) => laid_texts(g, out),
            usvg::Node::Text(t) => {
                let text: String = t.chunks().iter().map(|c| c.text()).collect();
                let fill = t
                    .chunks()
                    .iter()
                    .flat_map(|c| c.spans())
                    .find_map(|s| match s.fill().map(|f| f.paint()) {
                        Some(usvg::Paint::Color(c)) => Some((c.red, c.green, c.blue)),
                        _ => None,
                    })
                    .unwrap_or((0, 0, 0));
                if fill == (255, 255, 255) {
                    continue;
                }
                let b = t.abs_bounding_box();
                out.push(LaidText {
                    text,
                    left: b.left(),
                    top: b.top(),
                    right: b.right(),
                    bottom: b.bottom(),
                    fill,
                });
            }
            _ => {}
        }
    }
}

/// The share of the pixels in `t`'s box that are at least halfway from the white background to
/// the text's colour: its ink (thin grey letters of 10 px are mostly such pixels at their
/// stems; a white halo painted over the letters leaves none).
fn ink_share(t: &LaidText, width: u32, height: u32, rgba: &[u8]) -> f64 {
    let (x0, y0) = (
        t.left.floor().max(0.0) as u32,
        t.top.floor().max(0.0) as u32,
    );
    let (x1, y1) = (
        (t.right.ceil() as u32).min(width),
        (t.bottom.ceil() as u32).min(height),
    );
    let fill_depth = 3 * 255 - u32::from(t.fill.0) - u32::from(t.fill.1) - u32::from(t.fill.2);
    let (mut ink, mut all) = (0usize, 0usize);
    for y in y0..y1 {
        for x in x0..x1 {
            let i = 4 * (y * width + x) as usize;
            let depth = 3 * 255 - rgba[i..i + 3].iter().map(|&c| u32::from(c)).sum::<u32>();
            all += 1;
            if 2 * depth >= fill_depth {
                ink += 1;
            }
        }
    }
    ink as f64 / all.max(1) as f64
}

/// A text whose ink covers less than this share of its box is not legible there (letters of
/// 10-11 px cover a tenth to a quarter of theirs; a halo over the letters leaves almost none).
const LEGIBLE_INK_SHARE: f64 = 0.04;

/// What is not legible in one renderer's pixels (`rgba`, `size` pixels): each text of two
/// characters or more whose own colour covers too little of its box.
fn illegible(
    name: &str,
    renderer: &str,
    texts: &[LaidText],
    size: (u32, u32),
    rgba: &[u8],
) -> Vec<String> {
    texts
        .iter()
        .filter(|t| t.text.trim().chars().count() >= 2)
        .filter_map(|t| {
            let share = ink_share(t, size.0, size.1, rgba);
            (share < LEGIBLE_INK_SHARE).then(|| {
                format!(
                    "{name} in {renderer}: {:?} shows {:.1} % of its colour in its box {t:?}",
                    t.text,
                    100.0 * share
                )
            })
        })
        .collect()
}

#[test]
fn every_example_picture_has_its_texts_apart_inside_and_legible_in_resvg() {
    let options = render_options();
    let mut problems: Vec<String> = Vec::new();
    for (name, svg) in example_pictures() {
        let tree = usvg::Tree::from_str(svg, options).unwrap_or_else(|e| panic!("{name}: {e}"));
        let (width, height) = (tree.size().width(), tree.size().height());
        let mut texts = Vec::new();
        laid_texts(tree.root(), &mut texts);
        let drawn = count_elements(svg, "text") - count_class(svg, "text", "halo");
        assert_eq!(texts.len(), drawn, "{name}: usvg laid out every text");
        for t in &texts {
            if !(t.left >= 0.0 && t.top >= 0.0 && t.right <= width && t.bottom <= height) {
                problems.push(format!(
                    "{name}: {:?} leaves the {width} × {height} canvas: {t:?}",
                    t.text
                ));
            }
        }
        for (i, a) in texts.iter().enumerate() {
            for b in &texts[i + 1..] {
                let overlap_x = a.right.min(b.right) - a.left.max(b.left);
                let overlap_y = a.bottom.min(b.bottom) - a.top.max(b.top);
                if overlap_x > 0.5 && overlap_y > 0.5 {
                    problems.push(format!(
                        "{name}: {:?} and {:?} overlap ({overlap_x:.1} × {overlap_y:.1} px): \
                         {a:?} {b:?}",
                        a.text, b.text
                    ));
                }
            }
        }
        let mut pixmap =
            tiny_skia::Pixmap::new(width.ceil() as u32, height.ceil() as u32).expect("a canvas");
        resvg::render(&tree, tiny_skia::Transform::default(), &mut pixmap.as_mut());
        problems.extend(illegible(
            name,
            "resvg",
            &texts,
            (pixmap.width(), pixmap.height()),
            pixmap.data(),
        ));
        if let Ok(dir) = std::env::var("ROTORFLUTTER_PICTURES_DIR") {
            let path = std::path::Path::new(&dir).join(name.replace(".json", ".resvg.png"));
            pixmap.save_png(&path).expect("writes the PNG");
        }
    }
    assert!(problems.is_empty(), "{}", problems.join("\n"));
}

fn count_elements(svg: &str, tag: &str) -> usize {
    let doc = roxmltree::Document::parse(svg).expect("XML");
    doc.descendants().filter(|n| n.has_tag_name(tag)).count()
}

#[test]
fn every_example_picture_renders_legibly_in_librsvg() {
    if Command::new("rsvg-convert")
        .arg("--version")
        .output()
        .is_err()
    {
        eprintln!(
            "skipped: rsvg-convert is not installed (Debian: librsvg2-bin; .ci/run installs it)"
        );
        return;
    }
    let options = render_options();
    let dir = tempfile::tempdir().expect("temp dir");
    for (name, svg) in example_pictures() {
        let input = dir.path().join(name.replace(".json", ".svg"));
        let output = dir.path().join(name.replace(".json", ".png"));
        std::fs::write(&input, svg).expect("writes the picture");
        let run = Command::new("rsvg-convert")
            .args(["--format", "png", "--output"])
            .arg(&output)
            .arg(&input)
            .output()
            .expect("rsvg-convert runs");
        assert!(
            run.status.success() && run.stderr.is_empty(),
            "{name}: rsvg-convert: {}",
            String::from_utf8_lossy(&run.stderr)
        );
        let pixmap = tiny_skia::Pixmap::load_png(&output).expect("a PNG");
        let tree = usvg::Tree::from_str(svg, options).expect("SVG");
        assert_eq!(
            (pixmap.width(), pixmap.height()),
            (
                tree.size().width().ceil() as u32,
                tree.size().height().ceil() as u32
            ),
            "{name}: rsvg-convert's canvas"
        );
        let mut texts = Vec::new();
        laid_texts(tree.root(), &mut texts);
        // librsvg writes straight (not premultiplied) RGBA; over the opaque white background
        // the two are the same.
        let problems = illegible(
            name,
            "librsvg",
            &texts,
            (pixmap.width(), pixmap.height()),
            pixmap.data(),
        );
        assert!(problems.is_empty(), "{}", problems.join("\n"));
        if let Ok(dir) = std::env::var("ROTORFLUTTER_PICTURES_DIR") {
            let path = std::path::Path::new(&dir).join(name.replace(".json", ".rsvg.png"));
            std::fs::copy(&output, &path).expect("copies the PNG");
        }
    }
}

/// No picture relies on `paint-order` (a renderer that ignores it paints a halo over its text):
/// every halo is a separate element, under the text it serves.
#[test]
fn no_picture_relies_on_paint_order() {
    for (name, svg) in example_pictures() {
        assert!(!svg.contains("paint-order"), "{name} uses paint-order");
        let doc = roxmltree::Document::parse(svg).expect("XML");
        let texts: Vec<_> = doc
            .descendants()
            .filter(|n| n.has_tag_name("text"))
            .collect();
        for (i, t) in texts.iter().enumerate() {
            if t.attribute("class") == Some("halo") {
                let next = texts.get(i + 1).expect("a text after its halo");
                assert_eq!(next.text(), t.text(), "{name}: a halo right under its text");
                assert_eq!(next.attribute("x"), t.attribute("x"));
                assert_eq!(next.attribute("y"), t.attribute("y"));
            }
        }
    }
}

/// A mode keeps its name and its colour in every panel of a rotor's picture: the line and the
/// end label called F1 are drawn in one colour under every model.
#[test]
fn a_mode_has_one_colour_in_every_panel() {
    // The sweeps: a fan plot's lines are chains through names given at each speed on its own.
    for (name, svg) in example_pictures()
        .iter()
        .filter(|(_, svg)| svg.contains("sweep-damping-0"))
    {
        let doc = roxmltree::Document::parse(svg).expect("XML");
        let mut colours: std::collections::BTreeMap<String, String> = Default::default();
        for n in doc.descendants().filter(|n| {
            matches!(n.attribute("class"), Some("track") | Some("end-label"))
                && n.attribute("data-label").is_some()
        }) {
            let label = n.attribute("data-label").unwrap_or_default().to_string();
            let colour = n
                .attribute("stroke")
                .or(n.attribute("fill"))
                .unwrap_or_default()
                .to_string();
            if let Some(first) = colours.get(&label) {
                assert_eq!(first, &colour, "{name}: {label} in two colours");
            } else {
                colours.insert(label, colour);
            }
        }
    }
}

// ---------------------------------------------------------------------------------------------
// `rotorflutter run` shows a progress bar on stderr only where stderr is a terminal, and never
// with --quiet.
// ---------------------------------------------------------------------------------------------

/// The flutter sweep of the Goland wing (about a second of CPU time as shipped).
const SLOW_EXAMPLE: &str = "examples/goland-wing.json";

#[test]
fn run_prints_no_progress_where_stderr_is_not_a_terminal() {
    let out = Command::new(env!("CARGO_BIN_EXE_rotorflutter"))
        .current_dir(env!("CARGO_MANIFEST_DIR"))
        .args(["run", "--csv", SLOW_EXAMPLE])
        .output()
        .expect("rotorflutter runs");
    assert!(out.status.success());
    assert!(
        out.stderr.is_empty(),
        "stderr: {:?}",
        String::from_utf8_lossy(&out.stderr)
    );
    assert!(String::from_utf8_lossy(&out.stdout).starts_with("aero_model,"));
}

/// `rotorflutter run` of `document` with a terminal on stdout and stderr (util-linux `script`
/// gives it one): what the terminal shows.
fn on_a_terminal(document: &std::path::Path, extra: &[&str]) -> Option<String> {
    let available = Command::new("script").arg("--version").output();
    if available.is_err() {
        eprintln!("skipped: util-linux `script` (a pseudo-terminal for the run) is not installed");
        return None;
    }
    let command = format!(
        "{} run --csv {} {} >/dev/null",
        env!("CARGO_BIN_EXE_rotorflutter"),
        extra.join(" "),
        document.display()
    );
    let out = Command::new("script")
        .current_dir(env!("CARGO_MANIFEST_DIR"))
        .args(["--quiet", "--return", "--command", &command, "/dev/null"])
        .env("TERM", "xterm")
        .stdin(std::process::Stdio::null())
        .output()
        .expect("script runs");
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    Some(String::from_utf8_lossy(&out.stdout).into_owned())
}

#[test]
fn run_shows_a_progress_bar_on_a_terminal_unless_quiet() {
    // The Goland sweep with three times its points, every point solved densely (the dense
    // solver, every aerodynamic root listed): several seconds, well past the second after
    // which the bar appears, however fast the machine.
    let mut document = example("goland-wing.json");
    document["sweep"]["count"] = 181.into();
    document["solver"] = "dense".into();
    document["aerodynamic_roots"] = "all".into();
    let dir = tempfile::tempdir().expect("temp dir");
    let path = dir.path().join("goland-fine.json");
    std::fs::write(&path, document.to_string()).expect("writes the document");
    let Some(shown) = on_a_terminal(&path, &[]) else {
        return;
    };
    assert!(
        shown.contains("points"),
        "no bar on the terminal: {shown:?}"
    );
    let Some(quiet) = on_a_terminal(&path, &["--quiet"]) else {
        return;
    };
    assert!(
        !quiet.contains("points"),
        "a bar despite --quiet: {quiet:?}"
    );
}
