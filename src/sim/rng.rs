//! Counter-based random streams keyed by (seed, stable id, step).
//!
//! Draws never depend on which thread or system runs first: an entity's numbers at a step are a
//! pure function of the seed, its [`StableId`](super::StableId), the step and the draw index.
//! The mixing function is SplitMix64's finaliser (Steele, Lea & Flood, "Fast splittable
//! pseudorandom number generators", OOPSLA 2014); a dozen lines, so written here rather than
//! pulling a crate whose streams are sequential rather than counter-based.

/// The simulation seed.
#[derive(bevy_ecs::resource::Resource, Debug, Clone, Copy, PartialEq, Eq)]
pub struct Seed(pub u64);

#[inline]
fn mix(mut z: u64) -> u64 {
    z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
    z ^ (z >> 31)
}

const GOLDEN: u64 = 0x9e37_79b9_7f4a_7c15;

/// A random stream for one (seed, id, step); each call draws the next counter value.
#[derive(Debug, Clone)]
pub struct StreamRng {
    key: u64,
    counter: u64,
}

impl StreamRng {
    /// The stream of entity `id` at `step` under `seed`.
    pub fn new(seed: u64, id: u64, step: u64) -> Self {
        let key = mix(mix(mix(seed ^ GOLDEN).wrapping_add(id).wrapping_mul(GOLDEN)) ^ step);
        Self { key, counter: 0 }
    }
    /// 64 random bits.
    #[inline]
    pub fn next_u64(&mut self) -> u64 {
        self.counter += 1;
        mix(self.key.wrapping_add(self.counter.wrapping_mul(GOLDEN)))
    }
    /// Uniform in [0, 1).
    #[inline]
    pub fn f32(&mut self) -> f32 {
        (self.next_u64() >> 40) as f32 * (1.0 / (1u64 << 24) as f32)
    }
    /// Uniform in [0, 1).
    #[inline]
    pub fn f64(&mut self) -> f64 {
        (self.next_u64() >> 11) as f64 * (1.0 / (1u64 << 53) as f64)
    }
    /// Uniform in [lo, hi).
    #[inline]
    pub fn range_f32(&mut self, lo: f32, hi: f32) -> f32 {
        lo + (hi - lo) * self.f32()
    }
    /// A uniformly distributed unit vector (Marsaglia 1972: z uniform, azimuth uniform).
    pub fn unit_vec3(&mut self) -> glam::Vec3 {
        let z = self.range_f32(-1.0, 1.0);
        let phi = self.range_f32(0.0, std::f32::consts::TAU);
        let r = (1.0 - z * z).max(0.0).sqrt();
        glam::Vec3::new(r * phi.cos(), r * phi.sin(), z)
    }
}
