//! [`Gpt2Config`]: the shape of a GPT-2, read from and written to Hugging Face `config.json`.

use std::path::Path;

use serde::{Deserialize, Serialize};

use super::Error;

/// The activation of the MLP.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Activation {
    /// GELU with the tanh approximation (`gelu_new`, GPT-2's own).
    GeluTanh,
    /// Exact (erf) GELU (`gelu`).
    Gelu,
    /// ReLU (`relu`).
    Relu,
}

impl Activation {
    /// From Hugging Face's `activation_function` name.
    pub fn from_hf(name: &str) -> Option<Self> {
        match name {
            "gelu_new" | "gelu_pytorch_tanh" | "gelu_fast" => Some(Activation::GeluTanh),
            "gelu" => Some(Activation::Gelu),
            "relu" => Some(Activation::Relu),
            _ => None,
        }
    }
}

/// The configuration of a GPT-2 (Hugging Face's `GPT2Config` field names).
///
/// Unknown fields of a `config.json` are kept in [`extra`](Self::extra) and written back.
///
/// ```
/// use roblm::lm::Gpt2Config;
/// let c = Gpt2Config::gpt2();
/// assert_eq!((c.n_layer, c.n_head, c.n_embd), (12, 12, 768));
/// assert_eq!(c.inner_dim(), 3072);
/// ```
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Gpt2Config {
    /// Vocabulary size.
    pub vocab_size: i64,
    /// Longest sequence (positions).
    pub n_positions: i64,
    /// Hidden size.
    pub n_embd: i64,
    /// Number of blocks.
    pub n_layer: i64,
    /// Attention heads per block.
    pub n_head: i64,
    /// MLP inner size (`None`: 4 x `n_embd`).
    #[serde(default)]
    pub n_inner: Option<i64>,
    /// MLP activation (`gelu_new` for GPT-2).
    #[serde(default = "default_activation")]
    pub activation_function: String,
    /// Residual dropout.
    #[serde(default = "default_dropout")]
    pub resid_pdrop: f64,
    /// Embedding dropout.
    #[serde(default = "default_dropout")]
    pub embd_pdrop: f64,
    /// Attention dropout.
    #[serde(default = "default_dropout")]
    pub attn_pdrop: f64,
    /// LayerNorm epsilon.
    #[serde(default = "default_eps")]
    pub layer_norm_epsilon: f64,
    /// Standard deviation of the initial weights.
    #[serde(default = "default_init")]
    pub initializer_range: f64,
    /// Scale attention scores by 1/sqrt(head size).
    #[serde(default = "default_true")]
    pub scale_attn_weights: bool,
    /// Also scale them by 1/(layer index + 1).
    #[serde(default)]
    pub scale_attn_by_inverse_layer_idx: bool,
    /// Id of the begin token.
    #[serde(default)]
    pub bos_token_id: Option<i64>,
    /// Id of the end token.
    #[serde(default)]
    pub eos_token_id: Option<i64>,
    /// Other fields of the file, kept as they are.
    #[serde(flatten)]
    pub extra: serde_json::Map<String, serde_json::Value>,
}

fn default_activation() -> String {
    "gelu_new".to_string()
}
fn default_dropout() -> f64 {
    0.1
}
fn default_eps() -> f64 {
    1e-5
}
fn default_init() -> f64 {
    0.02
}
fn default_true() -> bool {
    true
}

impl Gpt2Config {
    /// A configuration with GPT-2's defaults and the given shape.
    pub fn with_shape(
        vocab_size: i64,
        n_positions: i64,
        n_embd: i64,
        n_layer: i64,
        n_head: i64,
    ) -> Self {
        Gpt2Config {
            vocab_size,
            n_positions,
            n_embd,
            n_layer,
            n_head,
            n_inner: None,
            activation_function: default_activation(),
            resid_pdrop: default_dropout(),
            embd_pdrop: default_dropout(),
            attn_pdrop: default_dropout(),
            layer_norm_epsilon: default_eps(),
            initializer_range: default_init(),
            scale_attn_weights: true,
            scale_attn_by_inverse_layer_idx: false,
            bos_token_id: None,
            eos_token_id: None,
            extra: serde_json::Map::new(),
        }
    }

    /// GPT-2 small, 124M parameters (`gpt2`).
    pub fn gpt2() -> Self {
        let mut c = Self::with_shape(50257, 1024, 768, 12, 12);
        c.bos_token_id = Some(50256);
        c.eos_token_id = Some(50256);
        c
    }

    /// GPT-2 medium, 355M parameters (`gpt2-medium`).
    pub fn gpt2_medium() -> Self {
        Self {
            n_embd: 1024,
            n_layer: 24,
            n_head: 16,
            ..Self::gpt2()
        }
    }

    /// The small subgoal model shipped in `models/`: 4 blocks of 128 wide, 4 heads,
    /// 256 positions (about 1M parameters, 4 MB), for a byte-level BPE vocabulary of
    /// `vocab_size` trained on ALFRED.
    pub fn alfred_small(vocab_size: i64) -> Self {
        Self::with_shape(vocab_size, 256, 128, 4, 4)
    }

    /// A tiny model for tests: 2 blocks of 32 wide, 4 heads, 128 positions.
    pub fn tiny(vocab_size: i64) -> Self {
        Self::with_shape(vocab_size, 128, 32, 2, 4)
    }

    /// A preset by name: `gpt2`, `gpt2-medium`, `alfred-small`, `tiny` (the last two take
    /// their vocabulary size from the tokenizer).
    pub fn preset(name: &str, vocab_size: i64) -> Option<Self> {
        match name {
            "gpt2" => Some(Self::gpt2()),
            "gpt2-medium" => Some(Self::gpt2_medium()),
            "alfred-small" => Some(Self::alfred_small(vocab_size)),
            "tiny" => Some(Self::tiny(vocab_size)),
            _ => None,
        }
    }

    /// The MLP inner size.
    pub fn inner_dim(&self) -> i64 {
        self.n_inner.unwrap_or(4 * self.n_embd)
    }

    /// The activation, or an error naming the unsupported one.
    pub fn activation(&self) -> Result<Activation, Error> {
        Activation::from_hf(&self.activation_function).ok_or_else(|| Error::Config {
            field: "activation_function".into(),
            message: format!("unsupported activation `{}`", self.activation_function),
        })
    }

    /// Checks the shape is usable.
    pub fn validate(&self) -> Result<(), Error> {
        let bad = |field: &str, message: String| Error::Config {
            field: field.into(),
            message,
        };
        for (field, v) in [
            ("vocab_size", self.vocab_size),
            ("n_positions", self.n_positions),
            ("n_embd", self.n_embd),
            ("n_layer", self.n_layer),
            ("n_head", self.n_head),
        ] {
            if v <= 0 {
                return Err(bad(field, format!("must be positive, is {v}")));
            }
        }
        if self.n_embd % self.n_head != 0 {
            return Err(bad(
                "n_head",
                format!("{} does not divide n_embd {}", self.n_head, self.n_embd),
            ));
        }
        if self
            .extra
            .get("reorder_and_upcast_attn")
            .and_then(|v| v.as_bool())
            == Some(true)
        {
            return Err(bad("reorder_and_upcast_attn", "unsupported".into()));
        }
        self.activation()?;
        Ok(())
    }

    /// Reads a `config.json`.
    pub fn load(path: impl AsRef<Path>) -> Result<Self, Error> {
        let path = path.as_ref();
        let text = std::fs::read_to_string(path).map_err(|e| Error::io(path, e))?;
        let config: Gpt2Config = serde_json::from_str(&text).map_err(|e| Error::Json {
            path: path.display().to_string(),
            message: e.to_string(),
        })?;
        config.validate()?;
        Ok(config)
    }

    /// Writes a `config.json` that Hugging Face `transformers` reads as a `GPT2LMHeadModel`.
    pub fn save(&self, path: impl AsRef<Path>) -> Result<(), Error> {
        let path = path.as_ref();
        let mut value = serde_json::to_value(self).map_err(|e| Error::Json {
            path: path.display().to_string(),
            message: e.to_string(),
        })?;
        if let Some(map) = value.as_object_mut() {
            map.entry("model_type").or_insert("gpt2".into());
            map.entry("architectures")
                .or_insert(serde_json::json!(["GPT2LMHeadModel"]));
            map.entry("tie_word_embeddings").or_insert(true.into());
            map.entry("n_ctx").or_insert(self.n_positions.into());
        }
        let text = serde_json::to_string_pretty(&value).map_err(|e| Error::Json {
            path: path.display().to_string(),
            message: e.to_string(),
        })?;
        super::write_atomic(path, text.as_bytes())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn reads_hf_config_and_keeps_unknown_fields() {
        let text = r#"{"vocab_size": 100, "n_positions": 32, "n_embd": 16, "n_layer": 2,
            "n_head": 2, "activation_function": "gelu_new", "model_type": "gpt2",
            "summary_type": "cls_index", "n_inner": null}"#;
        let c: Gpt2Config = serde_json::from_str(text).unwrap();
        c.validate().unwrap();
        assert_eq!(c.inner_dim(), 64);
        assert_eq!(c.extra["summary_type"], "cls_index");
        let back: Gpt2Config = serde_json::from_value(serde_json::to_value(&c).unwrap()).unwrap();
        assert_eq!(back, c);
    }

    #[test]
    fn rejects_bad_shapes() {
        let mut c = Gpt2Config::tiny(10);
        c.n_head = 3;
        assert!(matches!(c.validate(), Err(Error::Config { field, .. }) if field == "n_head"));
        c = Gpt2Config::tiny(10);
        c.activation_function = "swish".into();
        assert!(c.validate().is_err());
    }
}
