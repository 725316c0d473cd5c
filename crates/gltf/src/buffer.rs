//! The binary buffer: one buffer view per accessor, each starting on a 4-byte boundary.

use gltf_json::accessor::{ComponentType, GenericComponentType, Type};
use gltf_json::buffer::{Target, View};
use gltf_json::validation::{Checked, USize64};
use gltf_json::{Accessor, Index, Root, Value};

/// A glTF root under construction together with the bytes of its single buffer.
#[derive(Debug, Default)]
pub(crate) struct Builder {
    /// The JSON document.
    pub root: Root,
    /// The buffer's bytes; its length is always a multiple of 4.
    pub bin: Vec<u8>,
}

/// Component-wise minimum and maximum of `items`, as glTF writes them.
fn bounds<const N: usize>(items: &[[f32; N]]) -> (Value, Value) {
    let mut lo = [f32::INFINITY; N];
    let mut hi = [f32::NEG_INFINITY; N];
    for item in items {
        for k in 0..N {
            lo[k] = lo[k].min(item[k]);
            hi[k] = hi[k].max(item[k]);
        }
    }
    (Value::from(lo.to_vec()), Value::from(hi.to_vec()))
}

impl Builder {
    /// Appends `bytes` as a new buffer view, padding the buffer to 4 bytes after it.
    fn view(&mut self, bytes: &[u8], target: Option<Target>) -> Index<View> {
        let offset = self.bin.len();
        self.bin.extend_from_slice(bytes);
        self.bin.resize(self.bin.len().next_multiple_of(4), 0);
        self.root.push(View {
            buffer: Index::new(0),
            byte_length: USize64::from(bytes.len()),
            byte_offset: Some(USize64::from(offset)),
            byte_stride: None,
            name: None,
            target: target.map(Checked::Valid),
            extensions: None,
            extras: Default::default(),
        })
    }

    /// Adds an accessor over a new view holding `count` elements of `type_`.
    fn accessor(
        &mut self,
        bytes: &[u8],
        count: usize,
        component: ComponentType,
        type_: Type,
        target: Option<Target>,
        bounds: Option<(Value, Value)>,
    ) -> Index<Accessor> {
        let view = self.view(bytes, target);
        let (min, max) = bounds.unzip();
        self.root.push(Accessor {
            buffer_view: Some(view),
            byte_offset: None,
            count: USize64::from(count),
            component_type: Checked::Valid(GenericComponentType(component)),
            extensions: None,
            extras: Default::default(),
            type_: Checked::Valid(type_),
            min,
            max,
            name: None,
            normalized: false,
            sparse: None,
        })
    }

    /// Floats, `N` per element (`SCALAR`, `VEC2`, `VEC3` or `VEC4`), with min/max when `with_bounds`.
    pub fn floats<const N: usize>(&mut self, items: &[[f32; N]], target: Option<Target>, with_bounds: bool) -> Index<Accessor> {
        let type_ = match N {
            1 => Type::Scalar,
            2 => Type::Vec2,
            3 => Type::Vec3,
            _ => Type::Vec4,
        };
        let bytes: Vec<u8> = items.iter().flatten().flat_map(|v| v.to_le_bytes()).collect();
        let bounds = with_bounds.then(|| bounds(items));
        self.accessor(&bytes, items.len(), ComponentType::F32, type_, target, bounds)
    }

    /// Triangle indices.
    pub fn indices(&mut self, indices: &[u16]) -> Index<Accessor> {
        let bytes: Vec<u8> = indices.iter().flat_map(|i| i.to_le_bytes()).collect();
        self.accessor(&bytes, indices.len(), ComponentType::U16, Type::Scalar, Some(Target::ElementArrayBuffer), None)
    }
}
