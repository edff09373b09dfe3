//! Every shipped example's picture in two real renderers. resvg lays the text out with the
//! system's fonts (usvg's text bounding boxes): no two texts overlap, every text lies inside the
//! canvas, and every text shows its own ink in the rendered pixels (a halo painted over its
//! letters would leave none). rsvg-convert (librsvg, Debian's `librsvg2-bin`) renders every
//! picture too, and the same texts show their ink there; where it is not installed that part
//! says so and is skipped.

use super::*;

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
