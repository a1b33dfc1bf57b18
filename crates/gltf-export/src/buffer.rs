//! The one binary buffer: each array in its own buffer view, each view starting on a 4-byte
//! boundary (the format's alignment for every component type we write), little-endian.

use gltf_json::accessor::{ComponentType, GenericComponentType, Type};
use gltf_json::buffer::{Target, View};
use gltf_json::validation::{Checked, USize64};
use gltf_json::{Accessor, Index, Root};

#[derive(Default)]
pub(crate) struct Buffer {
    pub bytes: Vec<u8>,
}

/// An array to store: its bytes and how an accessor reads them.
pub(crate) struct Array {
    pub bytes: Vec<u8>,
    pub count: usize,
    pub component: ComponentType,
    pub kind: Type,
    /// Vertex data, index data, or neither (animation, inverse bind matrices).
    pub target: Option<Target>,
    /// Per-component bounds, where the format requires them.
    pub bounds: Option<(Vec<f32>, Vec<f32>)>,
}

impl Buffer {
    /// Stores the array in a new view and returns an accessor of it.
    pub fn push(&mut self, root: &mut Root, array: Array) -> Index<Accessor> {
        let offset = self.bytes.len();
        self.bytes.extend_from_slice(&array.bytes);
        self.bytes.resize(self.bytes.len().next_multiple_of(4), 0);
        let view = root.push(View {
            buffer: Index::new(0),
            byte_length: USize64::from(array.bytes.len()),
            byte_offset: Some(USize64::from(offset)),
            byte_stride: None,
            name: None,
            target: array.target.map(Checked::Valid),
            extensions: None,
            extras: Default::default(),
        });
        let (min, max) = match array.bounds {
            Some((min, max)) => (Some(min.into()), Some(max.into())),
            None => (None, None),
        };
        root.push(Accessor {
            buffer_view: Some(view),
            byte_offset: None,
            count: USize64::from(array.count),
            component_type: Checked::Valid(GenericComponentType(array.component)),
            extensions: None,
            extras: Default::default(),
            type_: Checked::Valid(array.kind),
            min,
            max,
            name: None,
            normalized: false,
            sparse: None,
        })
    }
}

/// Little-endian floats, `N` to an item, with their per-component bounds when asked.
pub(crate) fn floats<const N: usize>(
    items: &[[f32; N]],
    kind: Type,
    target: Option<Target>,
    with_bounds: bool,
) -> Array {
    let bytes = items
        .iter()
        .flatten()
        .flat_map(|v| v.to_le_bytes())
        .collect();
    let bounds = with_bounds.then(|| {
        let mut min = [f32::MAX; N];
        let mut max = [f32::MIN; N];
        for item in items {
            for (i, v) in item.iter().enumerate() {
                min[i] = min[i].min(*v);
                max[i] = max[i].max(*v);
            }
        }
        (min.to_vec(), max.to_vec())
    });
    Array {
        bytes,
        count: items.len(),
        component: ComponentType::F32,
        kind,
        target,
        bounds,
    }
}

pub(crate) fn joint_indices(items: &[[u16; 4]]) -> Array {
    Array {
        bytes: items
            .iter()
            .flatten()
            .flat_map(|v| v.to_le_bytes())
            .collect(),
        count: items.len(),
        component: ComponentType::U16,
        kind: Type::Vec4,
        target: Some(Target::ArrayBuffer),
        bounds: None,
    }
}

pub(crate) fn triangle_indices(indices: &[u32]) -> Array {
    Array {
        bytes: indices.iter().flat_map(|v| v.to_le_bytes()).collect(),
        count: indices.len(),
        component: ComponentType::U32,
        kind: Type::Scalar,
        target: Some(Target::ElementArrayBuffer),
        bounds: None,
    }
}
