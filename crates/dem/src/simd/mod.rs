//! Which implementation runs the engine's two hottest loops, the pair pass and the drift, and the
//! lane types they are written over.
//!
//! The contact law (`contact/`) and the vector passes (`pairs/vector.rs`,
//! `integrate/vector.rs`) are written once, generic over [`Real`] (arithmetic) and `Lanes`
//! (memory and masks). They are instantiated for:
//! - `f64`, one lane: the scalar passes, the portable reference;
//! - AVX2, four lanes (`avx2.rs`), on x86-64 processors that have it;
//! - AVX-512F, eight lanes (`avx512.rs`);
//! - NEON, two lanes (`neon.rs`), on aarch64.
//!
//! Every lane type performs the scalar code's operations one for one: IEEE additions,
//! multiplications, divisions and square roots, correctly rounded in every lane, no fused
//! multiply-add (which would round once where the scalar code rounds twice), and selects where
//! the scalar code compares. So each kernel gives the scalar kernel's bits, on any machine.

mod lanes;
pub(crate) use lanes::Lanes;
pub use lanes::Real;

#[cfg(target_arch = "x86_64")]
pub(crate) mod avx2;
#[cfg(target_arch = "x86_64")]
pub(crate) mod avx512;
#[cfg(target_arch = "aarch64")]
pub(crate) mod neon;

use std::fmt;

/// An instruction set the passes can be built for.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Isa {
    /// One value at a time; every processor.
    Scalar,
    /// Four f64 lanes (x86-64 with AVX2).
    Avx2,
    /// Eight f64 lanes (x86-64 with AVX-512F).
    Avx512,
    /// Two f64 lanes (aarch64, where NEON is part of the base instruction set).
    Neon,
}

impl Isa {
    /// Every instruction set, fastest last.
    pub const ALL: [Isa; 4] = [Isa::Scalar, Isa::Neon, Isa::Avx2, Isa::Avx512];

    /// The name used on the command line and in reports.
    pub fn name(self) -> &'static str {
        match self {
            Isa::Scalar => "scalar",
            Isa::Avx2 => "avx2",
            Isa::Avx512 => "avx512",
            Isa::Neon => "neon",
        }
    }

    /// The instruction set of a name ([`Isa::name`]), if any.
    pub fn from_name(name: &str) -> Option<Isa> {
        Isa::ALL.into_iter().find(|i| i.name() == name)
    }

    /// Whether this processor runs it.
    pub fn available(self) -> bool {
        match self {
            Isa::Scalar => true,
            #[cfg(target_arch = "x86_64")]
            Isa::Avx2 => is_x86_feature_detected!("avx2"),
            #[cfg(target_arch = "x86_64")]
            Isa::Avx512 => is_x86_feature_detected!("avx512f"),
            #[cfg(target_arch = "aarch64")]
            Isa::Neon => std::arch::is_aarch64_feature_detected!("neon"),
            #[allow(unreachable_patterns)]
            _ => false,
        }
    }
}

impl fmt::Display for Isa {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.name())
    }
}

/// Which passes run. Every kernel gives the same bits; a `Kernel` other than the scalar one
/// exists only where the processor runs its instructions ([`Kernel::new`] checks), so the
/// vector passes, which take one, cannot run where the instructions are missing.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub struct Kernel(Isa);

impl Kernel {
    /// The scalar passes.
    pub fn scalar() -> Kernel {
        Kernel(Isa::Scalar)
    }

    /// The passes of `isa`, if this processor runs them.
    pub fn new(isa: Isa) -> Option<Kernel> {
        isa.available().then_some(Kernel(isa))
    }

    /// The fastest passes this processor runs.
    pub fn best() -> Kernel {
        Kernel::available().last().unwrap_or_else(Kernel::scalar)
    }

    /// Every kernel this processor runs, the scalar one first and the fastest last.
    pub fn available() -> impl Iterator<Item = Kernel> {
        Isa::ALL.into_iter().filter_map(Kernel::new)
    }

    /// The kernel a command-line name asks for: `auto` (the fastest) or an [`Isa::name`].
    pub fn from_name(name: &str) -> Result<Kernel, KernelError> {
        if name == "auto" {
            return Ok(Kernel::best());
        }
        let isa = Isa::from_name(name).ok_or_else(|| KernelError::Unknown(name.to_string()))?;
        Kernel::new(isa).ok_or(KernelError::Missing(isa))
    }

    /// Its instruction set.
    pub fn isa(&self) -> Isa {
        self.0
    }

    /// Whether the vector pair pass reads the discs' kinematics from records of
    /// [x, y, v_x, v_y] (written by the drift, see [`crate::pairs::fill_records`]) instead of
    /// gathering from the per-disc arrays: where the instruction set has no fast gather (AVX2
    /// on AMD Zen, NEON), one 16-byte load gives two of a disc's values.
    pub fn uses_records(&self) -> bool {
        matches!(self.0, Isa::Avx2 | Isa::Neon)
    }

    /// The passes' name, for reports: `scalar`, `avx2`, `avx512` or `neon`.
    pub fn name(&self) -> &'static str {
        self.0.name()
    }
}

impl Default for Kernel {
    fn default() -> Self {
        Kernel::best()
    }
}

/// A kernel that cannot be had.
#[derive(Clone, Debug, PartialEq, Eq, thiserror::Error)]
pub enum KernelError {
    /// Not a kernel's name.
    #[error("unknown kernel `{0}`: use auto, scalar, avx2, avx512 or neon")]
    Unknown(String),
    /// This processor lacks its instructions.
    #[error("this processor cannot run the {0} kernel; it runs: {list}", list = runnable())]
    Missing(Isa),
}

fn runnable() -> String {
    Kernel::available()
        .map(|k| k.name())
        .collect::<Vec<_>>()
        .join(", ")
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn names_round_trip_and_missing_kernels_are_refused() {
        for isa in Isa::ALL {
            assert_eq!(Isa::from_name(isa.name()), Some(isa));
            match Kernel::from_name(isa.name()) {
                Ok(k) => assert!(isa.available() && k.isa() == isa),
                Err(e) => {
                    assert!(!isa.available());
                    assert!(e.to_string().contains("it runs: scalar"), "{e}");
                }
            }
        }
        assert_eq!(Kernel::from_name("auto"), Ok(Kernel::best()));
        assert!(matches!(
            Kernel::from_name("sse"),
            Err(KernelError::Unknown(_))
        ));
        assert_eq!(Kernel::available().next(), Some(Kernel::scalar()));
    }
}
