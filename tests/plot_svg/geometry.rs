//! The geometry of the flutter-sweep picture: every line inside its panel or visibly marked
//! where it leaves the scale, every end label at its own line, axes chosen from the data. The panels and their scales are read back from the SVG itself (clip rectangles and
//! tick labels), so these checks hold for any way of drawing that shows the same thing.

use super::*;

/// The shipped 7ad-like example, as shipped (40–200 %, three models): computed once, shared.
pub(super) fn seven_ad() -> &'static (FlutterSweepOutput, String) {
    static CELL: OnceLock<(FlutterSweepOutput, String)> = OnceLock::new();
    CELL.get_or_init(|| sweep_and_svg(example("7ad-like.json")))
}

pub(super) fn sweep_and_svg(mut document: Value) -> (FlutterSweepOutput, String) {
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
pub(super) struct PanelBox {
    pub(super) id: String,
    pub(super) left: f64,
    pub(super) top: f64,
    pub(super) right: f64,
    pub(super) bottom: f64,
    pub(super) y_lo: f64,
    pub(super) y_hi: f64,
}

impl PanelBox {
    /// The data value at pixel row `py`.
    pub(super) fn value_at(&self, py: f64) -> f64 {
        self.y_lo + (self.bottom - py) / (self.bottom - self.top) * (self.y_hi - self.y_lo)
    }

    pub(super) fn py(&self, value: f64) -> f64 {
        self.bottom - (value - self.y_lo) / (self.y_hi - self.y_lo) * (self.bottom - self.top)
    }
}

pub(super) fn number(node: roxmltree::Node, attribute: &str) -> f64 {
    node.attribute(attribute)
        .and_then(|v| v.parse().ok())
        .unwrap_or(f64::NAN)
}

/// The panels whose clip-path id starts with `prefix`, with their y scales.
pub(super) fn panels(doc: &roxmltree::Document, prefix: &str) -> Vec<PanelBox> {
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
pub(super) fn path_points(d: &str) -> Vec<(f64, f64)> {
    let numbers: Vec<f64> = d
        .split([' ', 'M', 'L', ','])
        .filter(|t| !t.is_empty())
        .filter_map(|t| t.parse().ok())
        .collect();
    numbers.chunks_exact(2).map(|c| (c[0], c[1])).collect()
}

/// A line drawn in a panel: its mode's name where the picture gives it (`data-label`), its
/// colour and its points [px].
pub(super) struct Track {
    pub(super) label: Option<String>,
    pub(super) colour: String,
    pub(super) points: Vec<(f64, f64)>,
}

/// The lines drawn in a panel (the paths in the group clipped to it, markers left out).
pub(super) fn tracks(doc: &roxmltree::Document, panel: &PanelBox) -> Vec<Track> {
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
pub(super) fn mode_values(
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
pub(super) fn assert_tracks_inside_or_marked(sweep: &FlutterSweepOutput, svg: &str, case: &str) {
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
pub(super) fn assert_end_labels_at_their_lines(svg: &str, case: &str) {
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
pub(super) fn assert_frequency_axis_spreads_the_modes(
    sweep: &FlutterSweepOutput,
    svg: &str,
    case: &str,
) {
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
