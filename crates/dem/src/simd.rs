//! Which implementation runs the engine's two hottest loops, the pair pass and the drift: the
//! scalar one everywhere, or, on x86-64 processors with AVX-512F, a vector one that gives the
//! same bits (`pairs/avx512.rs`, `integrate/avx512.rs`).

/// Proof that this processor has AVX-512F: only [`Token::detect`] makes one, so the vector
/// passes, which take one, cannot run where the instructions are missing.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Token(());

impl Token {
    /// A token if this processor runs the vector passes.
    pub fn detect() -> Option<Token> {
        #[cfg(target_arch = "x86_64")]
        if is_x86_feature_detected!("avx512f") {
            return Some(Token(()));
        }
        None
    }
}

/// Which passes run: the scalar ones, or the vector ones where the processor has them. Both
/// give the same bits; only [`Kernel::best`] picks the vector passes, after checking the
/// processor.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Kernel(Option<Token>);

impl Kernel {
    /// The scalar passes.
    pub fn scalar() -> Kernel {
        Kernel(None)
    }

    /// The fastest passes this processor runs.
    pub fn best() -> Kernel {
        Kernel(Token::detect())
    }

    /// The vector passes' token, when they run.
    pub fn token(&self) -> Option<Token> {
        self.0
    }

    /// The passes' name, for reports: `scalar` or `avx512`.
    pub fn name(&self) -> &'static str {
        match self.0 {
            None => "scalar",
            Some(_) => "avx512",
        }
    }
}

impl Default for Kernel {
    fn default() -> Self {
        Kernel::best()
    }
}
