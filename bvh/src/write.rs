//! The BVH writer. Numbers are written in their shortest form that parses back to the same
//! bits (Ryū), so parse → write → parse is lossless.

use crate::Bvh;
use std::io::{self, Write};

/// Appends the shortest round-trip text of `v` to `out`.
fn push_number(out: &mut Vec<u8>, buf: &mut ryu::Buffer, v: f64) {
    out.extend_from_slice(buf.format(v).as_bytes());
}

/// Writes `bvh` as BVH text (tabs for indentation, LF line endings, canonical channel names).
///
/// ```
/// use mocapsim_bvh::Bvh;
/// let text = "HIERARCHY\nROOT A\n{\nOFFSET 0 0 0\nCHANNELS 1 zROTATION\n}\nMOTION\nFrames: 1\nFrame Time: 0.1\n0.30000000000000004\n";
/// let bvh = Bvh::parse(text.as_bytes(), "inline").unwrap();
/// let written = bvh.to_bvh_string();
/// assert!(written.contains("CHANNELS 1 Zrotation"));
/// assert_eq!(Bvh::parse(written.as_bytes(), "again").unwrap(), bvh);
/// ```
pub fn write_bvh<W: Write>(bvh: &Bvh, mut w: W) -> io::Result<()> {
    let skeleton = &bvh.skeleton;
    let mut children: Vec<Vec<usize>> = vec![Vec::new(); skeleton.len()];
    for (i, j) in skeleton.joints().iter().enumerate() {
        if let Some(p) = j.parent {
            children[p].push(i);
        }
    }
    let mut out = Vec::with_capacity(64 * skeleton.len() + 16 * bvh.motion.values().len());
    let mut buf = ryu::Buffer::new();
    out.extend_from_slice(b"HIERARCHY\n");
    for root in skeleton.roots() {
        write_entry(bvh, &children, root, 0, &mut out, &mut buf);
    }
    out.extend_from_slice(b"MOTION\n");
    out.extend_from_slice(format!("Frames: {}\n", bvh.motion.frame_count()).as_bytes());
    out.extend_from_slice(b"Frame Time: ");
    push_number(&mut out, &mut buf, bvh.motion.frame_time());
    out.push(b'\n');
    w.write_all(&out)?;
    out.clear();
    for row in bvh.motion.frames() {
        for (k, &v) in row.iter().enumerate() {
            if k > 0 {
                out.push(b' ');
            }
            push_number(&mut out, &mut buf, v);
        }
        out.push(b'\n');
        if out.len() > 1 << 16 {
            w.write_all(&out)?;
            out.clear();
        }
    }
    w.write_all(&out)
}

fn indent(out: &mut Vec<u8>, depth: usize) {
    out.extend(std::iter::repeat_n(b'\t', depth));
}

fn write_entry(bvh: &Bvh, children: &[Vec<usize>], index: usize, depth: usize, out: &mut Vec<u8>, buf: &mut ryu::Buffer) {
    let joint = bvh.skeleton.joint(index);
    indent(out, depth);
    match joint.kind {
        crate::JointKind::Root => out.extend_from_slice(b"ROOT "),
        crate::JointKind::Joint => out.extend_from_slice(b"JOINT "),
        crate::JointKind::EndSite => out.extend_from_slice(b"End Site"),
    }
    if joint.is_end_site() && !joint.name.is_empty() {
        out.push(b' ');
    }
    out.extend_from_slice(joint.name.as_bytes());
    out.push(b'\n');
    indent(out, depth);
    out.extend_from_slice(b"{\n");
    indent(out, depth + 1);
    out.extend_from_slice(b"OFFSET");
    for v in joint.offset.to_array() {
        out.push(b' ');
        push_number(out, buf, v);
    }
    out.push(b'\n');
    if !joint.is_end_site() {
        indent(out, depth + 1);
        out.extend_from_slice(format!("CHANNELS {}", joint.channels.len()).as_bytes());
        for c in &joint.channels {
            out.extend_from_slice(format!(" {c}").as_bytes());
        }
        out.push(b'\n');
    }
    for &child in &children[index] {
        write_entry(bvh, children, child, depth + 1, out, buf);
    }
    indent(out, depth);
    out.extend_from_slice(b"}\n");
}
