//! The joint hierarchy: joints and End Sites in file order, each knowing its parent.

use crate::channel::Channel;
use glam::DVec3;
use serde::{Deserialize, Serialize};

/// What a hierarchy entry is.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize)]
pub enum JointKind {
    /// A `ROOT` entry (a file may have several).
    Root,
    /// A `JOINT` entry.
    Joint,
    /// An `End Site` entry: a leaf with an offset and no channels.
    EndSite,
}

/// One entry of the hierarchy.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Joint {
    /// The declared name. For End Sites this is the optional name some exporters write after
    /// `End Site`, or empty; [`Skeleton::display_name`] gives a readable name for any entry.
    pub name: String,
    /// Root, joint or End Site.
    pub kind: JointKind,
    /// Index of the parent entry; `None` for roots.
    pub parent: Option<usize>,
    /// The `OFFSET`: the joint's rest translation in its parent's frame.
    pub offset: DVec3,
    /// The channels in the order the file lists them.
    pub channels: Vec<Channel>,
    /// Column of this joint's first channel in a motion row.
    pub first_channel: usize,
}

impl Joint {
    /// True for End Sites.
    pub fn is_end_site(&self) -> bool {
        self.kind == JointKind::EndSite
    }

    /// The column of each of this joint's channels in a motion row.
    pub fn channel_columns(&self) -> std::ops::Range<usize> {
        self.first_channel..self.first_channel + self.channels.len()
    }
}

/// True when entry `i` sits more than [`crate::parse::MAX_DEPTH`] levels below its root.
fn depths_exceed(joints: &[Joint], i: usize) -> bool {
    let mut depth = 0;
    let mut at = i;
    while let Some(p) = joints[at].parent {
        depth += 1;
        if depth > crate::parse::MAX_DEPTH {
            return true;
        }
        at = p;
    }
    false
}

/// The whole hierarchy, in depth-first file order (a parent always precedes its children).
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
pub struct Skeleton {
    joints: Vec<Joint>,
    channel_count: usize,
}

impl Skeleton {
    /// Builds a skeleton from entries in depth-first order.
    ///
    /// Returns an error message if a parent index does not precede its child or channel
    /// columns are not laid out contiguously in order.
    pub fn new(joints: Vec<Joint>) -> Result<Self, String> {
        let mut column = 0;
        for (i, j) in joints.iter().enumerate() {
            if let Some(p) = j.parent {
                if p >= i {
                    return Err(format!("entry {i} ({}) has parent {p}, which does not precede it", j.name));
                }
                if joints[p].is_end_site() {
                    return Err(format!("entry {i} ({}) hangs below an End Site", j.name));
                }
            } else if j.kind != JointKind::Root {
                return Err(format!("entry {i} ({}) has no parent but is not a ROOT", j.name));
            }
            if j.first_channel != column {
                return Err(format!("entry {i} ({}) starts at column {} instead of {column}", j.name, j.first_channel));
            }
            if j.is_end_site() && !j.channels.is_empty() {
                return Err(format!("End Site entry {i} has channels"));
            }
            if depths_exceed(&joints, i) {
                return Err(format!("entry {i} ({}) is nested deeper than {} levels", j.name, crate::parse::MAX_DEPTH));
            }
            column += j.channels.len();
        }
        Ok(Skeleton { joints, channel_count: column })
    }

    /// All entries, End Sites included, in file order.
    pub fn joints(&self) -> &[Joint] {
        &self.joints
    }

    /// The entry at `index`.
    pub fn joint(&self, index: usize) -> &Joint {
        &self.joints[index]
    }

    /// Number of entries, End Sites included.
    pub fn len(&self) -> usize {
        self.joints.len()
    }

    /// True when the hierarchy has no entries.
    pub fn is_empty(&self) -> bool {
        self.joints.is_empty()
    }

    /// Number of values in one motion row.
    pub fn channel_count(&self) -> usize {
        self.channel_count
    }

    /// Indices of the ROOT and JOINT entries (End Sites left out), in file order.
    pub fn joint_indices(&self) -> impl Iterator<Item = usize> + '_ {
        self.joints.iter().enumerate().filter(|(_, j)| !j.is_end_site()).map(|(i, _)| i)
    }

    /// Indices of the End Sites.
    pub fn end_site_indices(&self) -> impl Iterator<Item = usize> + '_ {
        self.joints.iter().enumerate().filter(|(_, j)| j.is_end_site()).map(|(i, _)| i)
    }

    /// Indices of the roots.
    pub fn roots(&self) -> impl Iterator<Item = usize> + '_ {
        self.joints.iter().enumerate().filter(|(_, j)| j.parent.is_none()).map(|(i, _)| i)
    }

    /// Indices of the direct children of `index`.
    pub fn children(&self, index: usize) -> impl Iterator<Item = usize> + '_ {
        self.joints.iter().enumerate().skip(index + 1).filter(move |(_, j)| j.parent == Some(index)).map(|(i, _)| i)
    }

    /// The first ROOT or JOINT with this exact name.
    pub fn find(&self, name: &str) -> Option<usize> {
        self.joints.iter().position(|j| !j.is_end_site() && j.name == name)
    }

    /// Depth of an entry (roots are 0).
    pub fn depth(&self, index: usize) -> usize {
        let mut d = 0;
        let mut i = index;
        while let Some(p) = self.joints[i].parent {
            d += 1;
            i = p;
        }
        d
    }

    /// A name for any entry: the declared name, or `<parent>_End` for unnamed End Sites.
    pub fn display_name(&self, index: usize) -> String {
        let j = &self.joints[index];
        match (j.kind, j.parent) {
            (JointKind::EndSite, Some(p)) if j.name.is_empty() => format!("{}_End", self.joints[p].name),
            _ => j.name.clone(),
        }
    }
}
