//! Assembling the document (nodes, scene, bone meshes, animation) and writing it out.

use crate::animation;
use crate::axes::AxisConversion;
use crate::buffer::Builder;
use crate::mesh::capsule;
use crate::{GltfError, GltfOptions};
use base64::Engine as _;
use gltf_json::buffer::Target;
use gltf_json::material::{PbrBaseColorFactor, PbrMetallicRoughness, StrengthFactor};
use gltf_json::mesh::{Mode, Primitive, Semantic};
use gltf_json::validation::{Checked, USize64};
use gltf_json::{Buffer, Index, Material, Mesh, Node, Root, Scene};
use mocapsim_bvh::Kinematics;

/// Bones shorter than this (metres) get no capsule: zero-length End Sites and hip joints.
const MIN_BONE_M: f64 = 1e-4;

/// An exported glTF 2.0 asset: the JSON document and its single binary buffer.
///
/// Node `i` is skeleton entry `i` (End Sites included), named after it.
#[derive(Debug, Clone)]
pub struct GltfDocument {
    root: Root,
    bin: Vec<u8>,
}

impl GltfDocument {
    /// The JSON document; its one buffer has no `uri` (it is the GLB's BIN chunk).
    pub fn json(&self) -> &Root {
        &self.root
    }

    /// The buffer's bytes (a multiple of 4 long).
    pub fn bin(&self) -> &[u8] {
        &self.bin
    }

    /// The binary `.glb` file.
    pub fn to_glb(&self) -> Vec<u8> {
        let json = self.root.to_vec().expect("a glTF root always serializes");
        crate::glb::write(&json, &self.bin)
    }

    /// The `.gltf` text, with the buffer embedded as a base64 data URI.
    pub fn to_gltf_json(&self) -> String {
        let mut root = self.root.clone();
        let data = base64::engine::general_purpose::STANDARD.encode(&self.bin);
        root.buffers[0].uri = Some(format!("data:application/octet-stream;base64,{data}"));
        root.to_string_pretty().expect("a glTF root always serializes")
    }
}

/// Builds the document (see [`crate::gltf_from_bvh`]).
pub(crate) fn build(kin: &Kinematics<'_>, opts: &GltfOptions) -> Result<GltfDocument, GltfError> {
    let bvh = kin.bvh();
    let skeleton = &bvh.skeleton;
    let frames = opts.checked_frames(bvh)?;
    let conv = AxisConversion::new(opts.metres_per_unit, opts.up);
    let tracks = animation::sample(kin, &conv, frames.clone())?;

    let mut b = Builder::default();
    b.root.asset.generator = Some(format!("mocapsim-gltf {}", env!("CARGO_PKG_VERSION")));
    let material = b.root.push(Material {
        name: Some("bone".into()),
        pbr_metallic_roughness: PbrMetallicRoughness {
            base_color_factor: PbrBaseColorFactor([0.8, 0.62, 0.45, 1.0]),
            metallic_factor: StrengthFactor(0.0),
            roughness_factor: StrengthFactor(0.8),
            ..Default::default()
        },
        ..Default::default()
    });

    let first_row = bvh.motion.frame(frames.start);
    for i in 0..skeleton.len() {
        let children: Vec<usize> = skeleton.children(i).collect();
        let mut primitives = Vec::new();
        for &c in &children {
            let tip = conv.point(kin.local_transform(c, first_row).0);
            if tip.length() < MIN_BONE_M {
                continue;
            }
            let g = capsule(tip, f64::from(opts.body_radius_m));
            let position = b.floats(&g.positions, Some(Target::ArrayBuffer), true);
            let normal = b.floats(&g.normals, Some(Target::ArrayBuffer), false);
            let indices = b.indices(&g.indices);
            primitives.push(Primitive {
                attributes: [(Checked::Valid(Semantic::Positions), position), (Checked::Valid(Semantic::Normals), normal)].into(),
                extensions: None,
                extras: Default::default(),
                indices: Some(indices),
                material: Some(material),
                mode: Checked::Valid(Mode::Triangles),
                targets: None,
            });
        }
        let name = skeleton.display_name(i);
        let mesh = (!primitives.is_empty())
            .then(|| b.root.push(Mesh { extensions: None, extras: Default::default(), name: Some(name.clone()), primitives, weights: None }));
        let offset = conv.point(skeleton.joint(i).offset).as_vec3().to_array();
        b.root.push(Node {
            name: Some(name),
            translation: Some(offset),
            children: (!children.is_empty()).then(|| children.iter().map(|&c| Index::new(c as u32)).collect()),
            mesh,
            ..Default::default()
        });
    }
    let nodes = skeleton.roots().map(|r| Index::new(r as u32)).collect();
    let scene = b.root.push(Scene { extensions: None, extras: Default::default(), name: Some("capture".into()), nodes });
    b.root.scene = Some(scene);
    let animation = animation::write(&mut b, &tracks);
    b.root.push(animation);
    let byte_length = USize64::from(b.bin.len());
    b.root.push(Buffer { byte_length, name: None, uri: None, extensions: None, extras: Default::default() });
    Ok(GltfDocument { root: b.root, bin: b.bin })
}
