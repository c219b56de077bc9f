//! The replay page: one self-contained HTML file holding three.js, the page's script and style,
//! and the flights as data, so that it opens from disk with no server and no network.
//!
//! The flights are one JSON object in a `<script type="application/json">`; each series is a
//! base64 string of little-endian `Float32Array` values (times as `Float64Array`), every sample
//! kept: the page thins the lines it draws, never the data.

use std::path::Path;

use serde_json::{json, Value};

use super::{Track, ViewError};

/// The vendored three.js release embedded in every page.
pub const THREE_VERSION: &str = "0.170.0";

const THREE: &str = include_str!("../../assets/three/three.module.min.js");
const VIEWER_JS: &str = include_str!("../../assets/viewer/viewer.js");
const VIEWER_CSS: &str = include_str!("../../assets/viewer/viewer.css");
const VIEWER_HTML: &str = include_str!("../../assets/viewer/viewer.html");

/// Standard base64 (RFC 4648, padded).
fn base64(bytes: &[u8]) -> String {
    const ALPHABET: &[u8; 64] = b"ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
    let mut out = String::with_capacity(bytes.len().div_ceil(3) * 4);
    for chunk in bytes.chunks(3) {
        let b = [
            chunk[0],
            *chunk.get(1).unwrap_or(&0),
            *chunk.get(2).unwrap_or(&0),
        ];
        let n = (u32::from(b[0]) << 16) | (u32::from(b[1]) << 8) | u32::from(b[2]);
        for k in 0..4 {
            if k <= chunk.len() {
                out.push(ALPHABET[(n >> (18 - 6 * k) & 63) as usize] as char);
            } else {
                out.push('=');
            }
        }
    }
    out
}

fn f32s(values: impl Iterator<Item = f64>) -> Value {
    let bytes: Vec<u8> = values.flat_map(|v| (v as f32).to_le_bytes()).collect();
    Value::String(base64(&bytes))
}

fn f64s(values: &[f64]) -> Value {
    let bytes: Vec<u8> = values.iter().flat_map(|v| v.to_le_bytes()).collect();
    Value::String(base64(&bytes))
}

fn vec3(v: &nalgebra::Vector3<f64>) -> Value {
    json!([v.x, v.y, v.z])
}

fn track_json(track: &Track) -> Value {
    let mut columns = serde_json::Map::new();
    let mut put = |name: &str, values: Value| {
        columns.insert(name.to_string(), values);
    };
    for (k, axis) in ["x", "y", "z"].iter().enumerate() {
        put(axis, f32s(track.position.iter().map(|p| p[k])));
    }
    for (k, c) in ["qx", "qy", "qz", "qw"].iter().enumerate() {
        put(c, f32s(track.attitude.iter().map(|q| q[k])));
    }
    for k in 0..4 {
        put(
            &format!("w{}", k + 1),
            f32s(track.rotor_speeds.iter().map(|w| w[k])),
        );
    }
    put("tilt", f32s(track.tilt_degrees().into_iter()));
    if let (Some(plan), Some(cross), Some(error)) =
        (&track.plan, track.cross_track(), track.position_error())
    {
        for (k, axis) in ["x_ref", "y_ref", "z_ref"].iter().enumerate() {
            put(axis, f32s(plan.reference.iter().map(|p| p[k])));
        }
        put("cross_track", f32s(cross.into_iter()));
        put("position_error", f32s(error.into_iter()));
    }
    for (series, names) in [
        (&track.wind, ["wind_x", "wind_y", "wind_z"]),
        (&track.force, ["fx", "fy", "fz"]),
    ] {
        // A disturbance that is zero throughout is not worth an arrow.
        if let Some(values) = series.as_ref().filter(|v| v.iter().any(|w| w.norm() > 0.0)) {
            for (k, name) in names.iter().enumerate() {
                put(name, f32s(values.iter().map(|w| w[k])));
            }
        }
    }
    let v = &track.vehicle;
    json!({
        "name": track.name,
        "source": track.source,
        "samples": track.len(),
        "t": f64s(&track.t),
        "vehicle": {
            "name": v.name,
            "rotors": v.rotors.iter().map(vec3).collect::<Vec<_>>(),
            "rotor_radius": v.rotor_radius,
            "speed_range": [v.speed_range.0, v.speed_range.1],
        },
        "plan": track.plan.as_ref().map(|p| json!({"start": vec3(&p.start), "goal": vec3(&p.goal)})),
        "columns": columns,
    })
}

/// Text safe inside an HTML `<script>` element: no `</` can close it early.
fn in_script(text: &str) -> String {
    text.replace("</", "<\\/")
}

/// The page for `tracks` (several flights share one scene), titled `title`.
pub fn page(tracks: &[Track], title: &str) -> Result<String, ViewError> {
    if tracks.is_empty() {
        return Err(ViewError::Nothing);
    }
    let data = json!({
        "title": title,
        "three": THREE_VERSION,
        "flights": tracks.iter().map(track_json).collect::<Vec<_>>(),
    });
    let title_html = title
        .replace('&', "&amp;")
        .replace('<', "&lt;")
        .replace('>', "&gt;");
    // three.js is a module; a module cannot import a bare name from file://, so the page keeps
    // its text inert and imports it from a Blob URL (viewer.js does).
    let parts = [
        ("title", title_html),
        ("css", VIEWER_CSS.to_string()),
        ("three_version", THREE_VERSION.to_string()),
        ("three", in_script(THREE)),
        ("data", in_script(&data.to_string())),
        ("viewer", in_script(VIEWER_JS)),
    ];
    Ok(fill(VIEWER_HTML, &parts))
}

/// The template with each `{{name}}` replaced by its text, in one pass (so that no inserted
/// text is read as a placeholder).
fn fill(template: &str, parts: &[(&str, String)]) -> String {
    let mut out =
        String::with_capacity(template.len() + parts.iter().map(|p| p.1.len()).sum::<usize>());
    let mut rest = template;
    while let Some(open) = rest.find("{{") {
        out.push_str(&rest[..open]);
        let after = &rest[open + 2..];
        let found = after.find("}}").and_then(|close| {
            let name = &after[..close];
            parts
                .iter()
                .find(|(n, _)| *n == name)
                .map(|(_, text)| (text, close))
        });
        match found {
            Some((text, close)) => {
                out.push_str(text);
                rest = &after[close + 2..];
            }
            None => {
                out.push_str("{{");
                rest = after;
            }
        }
    }
    out.push_str(rest);
    out
}

/// Writes the page for `tracks` to `path`.
pub fn write_page(path: &Path, tracks: &[Track], title: &str) -> Result<(), ViewError> {
    let html = page(tracks, title)?;
    std::fs::write(path, html).map_err(|source| ViewError::Io {
        path: path.display().to_string(),
        source,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn base64_matches_rfc4648() {
        assert_eq!(base64(b""), "");
        assert_eq!(base64(b"f"), "Zg==");
        assert_eq!(base64(b"fo"), "Zm8=");
        assert_eq!(base64(b"foo"), "Zm9v");
        assert_eq!(base64(b"foobar"), "Zm9vYmFy");
        assert_eq!(base64(&[0xff, 0xfe, 0xfd, 0x00]), "//79AA==");
    }

    /// Standard base64 back to bytes (the test's own, to check the writer).
    fn unbase64(text: &str) -> Vec<u8> {
        let value = |c: u8| match c {
            b'A'..=b'Z' => c - b'A',
            b'a'..=b'z' => c - b'a' + 26,
            b'0'..=b'9' => c - b'0' + 52,
            b'+' => 62,
            _ => 63,
        };
        let digits: Vec<u8> = text.bytes().filter(|&c| c != b'=').map(value).collect();
        let mut out = Vec::new();
        for chunk in digits.chunks(4) {
            let n = chunk
                .iter()
                .enumerate()
                .fold(0u32, |n, (k, &d)| n | u32::from(d) << (18 - 6 * k));
            out.extend(n.to_be_bytes()[1..chunk.len()].iter());
        }
        out
    }

    #[test]
    fn the_page_holds_every_sample() {
        let vehicle = crate::Vehicle::hummingbird();
        let text: String = std::iter::once(
            "t,x,y,z,qx,qy,qz,qw,w1,w2,w3,w4,x_ref,y_ref,z_ref,fx,fy,fz\n".to_string(),
        )
        .chain((0..1000).map(|i| {
            let t = i as f64 * 0.001;
            format!(
                "{t},{},{},5,0,0,0,1,400,401,402,403,{t},0,5,{},0,0\n",
                t + 1e-3,
                -t,
                2.0 * t
            )
        }))
        .collect();
        let track = super::super::parse_track(&text, "f.csv", "f", &vehicle).unwrap();
        let html = page(&[track], "t").unwrap();
        let start = html.find(r#"id="flight-data">"#).unwrap() + 17;
        let end = start + html[start..].find("</script>").unwrap();
        let data: Value = serde_json::from_str(&html[start..end]).unwrap();
        let flight = &data["flights"][0];
        assert_eq!(flight["samples"], 1000);
        let column = |name: &str| -> Vec<f32> {
            unbase64(flight["columns"][name].as_str().unwrap())
                .chunks(4)
                .map(|b| f32::from_le_bytes([b[0], b[1], b[2], b[3]]))
                .collect()
        };
        let times: Vec<f64> = unbase64(flight["t"].as_str().unwrap())
            .chunks(8)
            .map(|b| f64::from_le_bytes(b.try_into().unwrap()))
            .collect();
        assert_eq!(times.len(), 1000);
        assert_eq!(times[999], 0.999);
        let x = column("x");
        assert_eq!(x.len(), 1000);
        assert_eq!(x[999], (0.999f64 + 1e-3) as f32);
        assert_eq!(column("fx")[500], 1.0);
        assert_eq!(column("cross_track")[10], 0.01f32);
        assert!(
            flight["columns"].get("wind_x").is_none(),
            "no wind recorded"
        );
        assert_eq!(flight["plan"]["goal"], json!([0.999, 0.0, 5.0]));
    }

    #[test]
    fn placeholders_are_filled_once() {
        let parts = [("a", "{{b}}".to_string()), ("b", "x".to_string())];
        assert_eq!(fill("<{{a}}|{{b}}|{{c}}>", &parts), "<{{b}}|x|{{c}}>");
    }

    #[test]
    fn scripts_cannot_be_closed_early() {
        assert_eq!(in_script("a</script>b"), "a<\\/script>b");
    }
}
