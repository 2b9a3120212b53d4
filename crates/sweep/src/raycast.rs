//! Exact hard-shadow visibility on the CPU: a ray from a surface point to the light, tested
//! against the casters' triangles through a bounding-volume hierarchy (median split on the
//! longest axis, ray-box slab tests, Möller–Trumbore for the triangles), all in f64.

use glam::DVec3;

#[derive(Clone, Copy)]
struct Aabb {
    min: DVec3,
    max: DVec3,
}

impl Aabb {
    fn empty() -> Self {
        Self { min: DVec3::splat(f64::INFINITY), max: DVec3::splat(f64::NEG_INFINITY) }
    }

    fn grow(&mut self, p: DVec3) {
        self.min = self.min.min(p);
        self.max = self.max.max(p);
    }

    /// Whether the ray `origin + t dir`, `t` in `[t0, t1]`, meets the box.
    fn hit(&self, origin: DVec3, inv_dir: DVec3, t0: f64, t1: f64) -> bool {
        let a = (self.min - origin) * inv_dir;
        let b = (self.max - origin) * inv_dir;
        let near = a.min(b).max_element().max(t0);
        let far = a.max(b).min_element().min(t1);
        near <= far
    }
}

enum Node {
    Leaf { bounds: Aabb, first: usize, count: usize },
    Inner { bounds: Aabb, left: usize, right: usize },
}

/// Triangles in world space, ready for occlusion queries.
pub struct Bvh {
    triangles: Vec<[DVec3; 3]>,
    nodes: Vec<Node>,
}

const LEAF_SIZE: usize = 4;

impl Bvh {
    pub fn new(mut triangles: Vec<[DVec3; 3]>) -> Self {
        let mut nodes = Vec::new();
        if !triangles.is_empty() {
            let len = triangles.len();
            build(&mut triangles, 0, len, &mut nodes);
        }
        Self { triangles, nodes }
    }

    pub fn triangle_count(&self) -> usize {
        self.triangles.len()
    }

    /// Whether a triangle lies on the segment from `from` to `to`, ignoring hits closer than
    /// `skip` to `from` (the surface the point lies on).
    pub fn occluded(&self, from: DVec3, to: DVec3, skip: f64) -> bool {
        if self.nodes.is_empty() {
            return false;
        }
        let delta = to - from;
        let length = delta.length();
        let dir = delta / length;
        let inv_dir = dir.recip();
        let mut stack = vec![0usize];
        while let Some(i) = stack.pop() {
            match &self.nodes[i] {
                Node::Leaf { bounds, first, count } => {
                    if bounds.hit(from, inv_dir, skip, length)
                        && self.triangles[*first..first + count].iter().any(|t| hits(t, from, dir, skip, length))
                    {
                        return true;
                    }
                }
                Node::Inner { bounds, left, right } => {
                    if bounds.hit(from, inv_dir, skip, length) {
                        stack.push(*left);
                        stack.push(*right);
                    }
                }
            }
        }
        false
    }
}

/// Builds the node for `triangles[first..first + count]` and returns its index.
fn build(triangles: &mut [[DVec3; 3]], first: usize, count: usize, nodes: &mut Vec<Node>) -> usize {
    let slice = &mut triangles[first..first + count];
    let mut bounds = Aabb::empty();
    let mut centres = Aabb::empty();
    for t in slice.iter() {
        t.iter().for_each(|&p| bounds.grow(p));
        centres.grow((t[0] + t[1] + t[2]) / 3.0);
    }
    let index = nodes.len();
    if count <= LEAF_SIZE {
        nodes.push(Node::Leaf { bounds, first, count });
        return index;
    }
    let extent = centres.max - centres.min;
    let axis = if extent.x >= extent.y && extent.x >= extent.z {
        0
    } else if extent.y >= extent.z {
        1
    } else {
        2
    };
    let half = count / 2;
    slice.select_nth_unstable_by(half, |a, b| {
        let ca = a[0][axis] + a[1][axis] + a[2][axis];
        let cb = b[0][axis] + b[1][axis] + b[2][axis];
        ca.total_cmp(&cb)
    });
    nodes.push(Node::Leaf { bounds, first, count: 0 }); // replaced below
    let left = build(triangles, first, half, nodes);
    let right = build(triangles, first + half, count - half, nodes);
    nodes[index] = Node::Inner { bounds, left, right };
    index
}

/// Möller–Trumbore, both sides, for `t` in `(skip, max)`.
fn hits(t: &[DVec3; 3], origin: DVec3, dir: DVec3, skip: f64, max: f64) -> bool {
    let e1 = t[1] - t[0];
    let e2 = t[2] - t[0];
    let p = dir.cross(e2);
    let det = e1.dot(p);
    if det.abs() < 1e-14 {
        return false;
    }
    let inv = 1.0 / det;
    let s = origin - t[0];
    let u = s.dot(p) * inv;
    if !(0.0..=1.0).contains(&u) {
        return false;
    }
    let q = s.cross(e1);
    let v = dir.dot(q) * inv;
    if v < 0.0 || u + v > 1.0 {
        return false;
    }
    let distance = e2.dot(q) * inv;
    distance > skip && distance < max
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A unit square at height `y` in x, z in [-0.5, 0.5], as two triangles.
    fn square(y: f64) -> Vec<[DVec3; 3]> {
        let p = |x, z| DVec3::new(x, y, z);
        vec![[p(-0.5, -0.5), p(0.5, -0.5), p(0.5, 0.5)], [p(-0.5, -0.5), p(0.5, 0.5), p(-0.5, 0.5)]]
    }

    #[test]
    fn a_square_shadows_exactly_the_points_below_it() {
        // Many copies far away, so the hierarchy has depth.
        let mut triangles = square(1.0);
        for i in 0..200 {
            triangles.extend(square(1.0).into_iter().map(|t| t.map(|p| p + DVec3::new(10.0 + i as f64, 0.0, 0.0))));
        }
        let bvh = Bvh::new(triangles);
        let light = DVec3::new(0.0, 10.0, 0.0);
        assert!(bvh.occluded(DVec3::new(0.2, 0.0, -0.3), light, 1e-6));
        assert!(!bvh.occluded(DVec3::new(0.7, 0.0, 0.0), light, 1e-6));
        // A point on the square itself is not shadowed by it (the skip distance).
        assert!(!bvh.occluded(DVec3::new(0.1, 1.0, 0.1), light, 1e-3));
        // Nor is a point above it.
        assert!(!bvh.occluded(DVec3::new(0.0, 2.0, 0.0), light, 1e-6));
    }
}
