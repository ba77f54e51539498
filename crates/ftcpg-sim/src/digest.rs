//! A platform-independent digest of the simulation state for golden tests.

/// FNV-1a over the exact bit patterns of the values fed to it.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct StateDigest(u64);

impl Default for StateDigest {
    fn default() -> Self {
        Self(0xcbf2_9ce4_8422_2325)
    }
}

impl StateDigest {
    pub fn add_bytes(&mut self, bytes: &[u8]) {
        for b in bytes {
            self.0 ^= *b as u64;
            self.0 = self.0.wrapping_mul(0x0000_0100_0000_01b3);
        }
    }

    pub fn add_f32(&mut self, v: f32) {
        self.add_bytes(&v.to_bits().to_le_bytes());
    }

    pub fn add_f32s(&mut self, vs: &[f32]) {
        for v in vs {
            self.add_f32(*v);
        }
    }

    pub fn add_u64(&mut self, v: u64) {
        self.add_bytes(&v.to_le_bytes());
    }

    pub fn value(self) -> u64 {
        self.0
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn fnv1a_reference() {
        let mut d = StateDigest::default();
        d.add_bytes(b"a");
        assert_eq!(d.value(), 0xaf63_dc4c_8601_ec8c);
    }
}
