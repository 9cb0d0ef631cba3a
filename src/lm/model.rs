//! [`Gpt2`]: the GPT-2 language model in libtorch, laid out like Hugging Face's
//! `GPT2LMHeadModel` so its checkpoints load and save unchanged.
//!
//! Token and position embeddings, `n_layer` pre-LayerNorm blocks (fused causal
//! self-attention through `scaled_dot_product_attention`, a GELU-tanh MLP), a final
//! LayerNorm and an LM head tied to the token embedding. Projections are Hugging Face's
//! `Conv1D`: weights stored `[in, out]`, applied as `bias + x @ weight`. Parameter paths
//! are the checkpoint keys (`transformer.h.0.attn.c_attn.weight`).
//!
//! A [`KvCache`] keeps each block's keys and values in preallocated buffers, so a decoding
//! step costs one position; a padding mask lets prompts of different lengths share a batch
//! (left-padded, positions counted over real tokens only, as Hugging Face does).

use std::collections::HashMap;
use std::path::Path;

use tch::nn::{self, Init};
use tch::{Device, Kind, Tensor};

use super::config::{Activation, Gpt2Config};
use super::Error;

/// Parameters that decay under AdamW (matrices) are in this optimiser group; biases,
/// LayerNorms and embeddings are in group 0.
pub(crate) const DECAY_GROUP: usize = 1;

/// Hugging Face's `Conv1D`: `y = b + x W` with `W` of shape `[in, out]`.
#[derive(Debug)]
struct Conv1d {
    weight: Tensor,
    bias: Tensor,
}

impl Conv1d {
    fn new(path: nn::Path, n_in: i64, n_out: i64, stdev: f64) -> Self {
        let weight = path.set_group(DECAY_GROUP).var(
            "weight",
            &[n_in, n_out],
            Init::Randn { mean: 0.0, stdev },
        );
        let bias = path.var("bias", &[n_out], Init::Const(0.0));
        Conv1d { weight, bias }
    }

    fn forward(&self, x: &Tensor) -> Result<Tensor, Error> {
        let size = x.size();
        let n_in = self.weight.size()[0];
        let flat = x.f_reshape([-1, n_in])?;
        let y = self.bias.f_addmm(&flat, &self.weight)?;
        let mut out_size = size;
        if let Some(last) = out_size.last_mut() {
            *last = self.weight.size()[1];
        }
        Ok(y.f_reshape(out_size.as_slice())?)
    }
}

#[derive(Debug)]
struct LayerNorm {
    weight: Tensor,
    bias: Tensor,
    eps: f64,
    dim: i64,
}

impl LayerNorm {
    fn new(path: nn::Path, cfg: &Gpt2Config) -> Self {
        LayerNorm {
            weight: path.var("weight", &[cfg.n_embd], Init::Const(1.0)),
            bias: path.var("bias", &[cfg.n_embd], Init::Const(0.0)),
            eps: cfg.layer_norm_epsilon,
            dim: cfg.n_embd,
        }
    }

    fn forward(&self, x: &Tensor) -> Result<Tensor, Error> {
        Ok(x.f_layer_norm(
            [self.dim],
            Some(&self.weight),
            Some(&self.bias),
            self.eps,
            true,
        )?)
    }
}

/// Where attention may look: the cache's position and the optional padding mask.
struct AttentionView<'a> {
    /// Positions already in the cache before this call.
    past: i64,
    /// `[B, 1, T, past + T]` boolean mask, or `None` for plain causal attention.
    mask: Option<&'a Tensor>,
}

#[derive(Debug)]
struct Attention {
    c_attn: Conv1d,
    c_proj: Conv1d,
    n_head: i64,
    head_dim: i64,
    scale: f64,
    attn_pdrop: f64,
    resid_pdrop: f64,
}

impl Attention {
    fn new(path: nn::Path, cfg: &Gpt2Config, layer: usize) -> Self {
        let std = cfg.initializer_range;
        let proj_std = std / (2.0 * cfg.n_layer as f64).sqrt();
        let head_dim = cfg.n_embd / cfg.n_head;
        let mut scale = if cfg.scale_attn_weights {
            1.0 / (head_dim as f64).sqrt()
        } else {
            1.0
        };
        if cfg.scale_attn_by_inverse_layer_idx {
            scale /= (layer + 1) as f64;
        }
        Attention {
            c_attn: Conv1d::new(&path / "c_attn", cfg.n_embd, 3 * cfg.n_embd, std),
            c_proj: Conv1d::new(&path / "c_proj", cfg.n_embd, cfg.n_embd, proj_std),
            n_head: cfg.n_head,
            head_dim,
            scale,
            attn_pdrop: cfg.attn_pdrop,
            resid_pdrop: cfg.resid_pdrop,
        }
    }

    fn forward(
        &self,
        x: &Tensor,
        view: &AttentionView,
        cache: Option<&mut (Tensor, Tensor)>,
        train: bool,
    ) -> Result<Tensor, Error> {
        let (b, t, c) = x.size3()?;
        let qkv = self.c_attn.forward(x)?;
        let heads = |t_: &Tensor| -> Result<Tensor, Error> {
            Ok(t_
                .f_view([b, t, self.n_head, self.head_dim])?
                .f_transpose(1, 2)?)
        };
        let parts = qkv.f_split(c, 2)?;
        let [q, k, v] = parts.as_slice() else {
            return Err(Error::Shape("c_attn output does not split in three".into()));
        };
        let (q, mut k, mut v) = (heads(q)?, heads(k)?, heads(v)?);
        if let Some((k_cache, v_cache)) = cache {
            k_cache.f_narrow(2, view.past, t)?.f_copy_(&k)?;
            v_cache.f_narrow(2, view.past, t)?.f_copy_(&v)?;
            k = k_cache.f_narrow(2, 0, view.past + t)?;
            v = v_cache.f_narrow(2, 0, view.past + t)?;
        }
        let dropout = if train { self.attn_pdrop } else { 0.0 };
        let y = match view.mask {
            Some(mask) => Tensor::f_scaled_dot_product_attention(
                &q,
                &k,
                &v,
                Some(mask),
                dropout,
                false,
                self.scale,
                false,
            )?,
            // A single new position may see the whole cache; otherwise plain causal.
            None => Tensor::f_scaled_dot_product_attention::<Tensor>(
                &q,
                &k,
                &v,
                None,
                dropout,
                !(view.past > 0 && t == 1),
                self.scale,
                false,
            )?,
        };
        let y = y.f_transpose(1, 2)?.f_contiguous()?.f_view([b, t, c])?;
        Ok(self
            .c_proj
            .forward(&y)?
            .f_dropout(self.resid_pdrop, train)?)
    }
}

#[derive(Debug)]
struct Mlp {
    c_fc: Conv1d,
    c_proj: Conv1d,
    activation: Activation,
    resid_pdrop: f64,
}

impl Mlp {
    fn new(path: nn::Path, cfg: &Gpt2Config) -> Result<Self, Error> {
        let std = cfg.initializer_range;
        let proj_std = std / (2.0 * cfg.n_layer as f64).sqrt();
        Ok(Mlp {
            c_fc: Conv1d::new(&path / "c_fc", cfg.n_embd, cfg.inner_dim(), std),
            c_proj: Conv1d::new(&path / "c_proj", cfg.inner_dim(), cfg.n_embd, proj_std),
            activation: cfg.activation()?,
            resid_pdrop: cfg.resid_pdrop,
        })
    }

    fn forward(&self, x: &Tensor, train: bool) -> Result<Tensor, Error> {
        let h = self.c_fc.forward(x)?;
        let h = match self.activation {
            Activation::GeluTanh => h.f_gelu("tanh")?,
            Activation::Gelu => h.f_gelu("none")?,
            Activation::Relu => h.f_relu()?,
        };
        Ok(self
            .c_proj
            .forward(&h)?
            .f_dropout(self.resid_pdrop, train)?)
    }
}

#[derive(Debug)]
struct Block {
    ln_1: LayerNorm,
    attn: Attention,
    ln_2: LayerNorm,
    mlp: Mlp,
}

impl Block {
    fn new(path: nn::Path, cfg: &Gpt2Config, layer: usize) -> Result<Self, Error> {
        Ok(Block {
            ln_1: LayerNorm::new(&path / "ln_1", cfg),
            attn: Attention::new(&path / "attn", cfg, layer),
            ln_2: LayerNorm::new(&path / "ln_2", cfg),
            mlp: Mlp::new(&path / "mlp", cfg)?,
        })
    }

    fn forward(
        &self,
        x: &Tensor,
        view: &AttentionView,
        cache: Option<&mut (Tensor, Tensor)>,
        train: bool,
    ) -> Result<Tensor, Error> {
        let x = x.f_add(
            &self
                .attn
                .forward(&self.ln_1.forward(x)?, view, cache, train)?,
        )?;
        Ok(x.f_add(&self.mlp.forward(&self.ln_2.forward(&x)?, train)?)?)
    }
}

/// Keys and values of every block for a batch of sequences, in buffers preallocated to a
/// capacity, plus each row's padding and next position.
#[derive(Debug)]
pub struct KvCache {
    layers: Vec<(Tensor, Tensor)>,
    /// Positions filled.
    len: i64,
    capacity: i64,
    /// `[B, capacity]`: which filled slots hold real tokens (`None`: all of them).
    valid: Option<Tensor>,
    /// `[B]`: the position id of each row's next token.
    next_position: Tensor,
}

impl KvCache {
    /// Positions filled so far.
    pub fn len(&self) -> i64 {
        self.len
    }

    /// Whether nothing is cached yet.
    pub fn is_empty(&self) -> bool {
        self.len == 0
    }

    /// Room left.
    pub fn remaining(&self) -> i64 {
        self.capacity - self.len
    }

    /// Keeps the rows `index` (in that order), e.g. to follow beams.
    pub fn reorder(&mut self, index: &Tensor) -> Result<(), Error> {
        for (k, v) in &mut self.layers {
            *k = k.f_index_select(0, index)?;
            *v = v.f_index_select(0, index)?;
        }
        if let Some(valid) = &mut self.valid {
            *valid = valid.f_index_select(0, index)?;
        }
        self.next_position = self.next_position.f_index_select(0, index)?;
        Ok(())
    }
}

/// A GPT-2 with its parameters in a [`nn::VarStore`].
#[derive(Debug)]
pub struct Gpt2 {
    vs: nn::VarStore,
    config: Gpt2Config,
    wte: Tensor,
    wpe: Tensor,
    blocks: Vec<Block>,
    ln_f: LayerNorm,
    embd_pdrop: f64,
}

impl Gpt2 {
    /// A freshly initialised model (GPT-2's initialisation) on `device`.
    pub fn new(config: &Gpt2Config, device: Device) -> Result<Self, Error> {
        config.validate()?;
        let vs = nn::VarStore::new(device);
        let root = vs.root() / "transformer";
        let std = config.initializer_range;
        let wte = (&root / "wte").var(
            "weight",
            &[config.vocab_size, config.n_embd],
            Init::Randn {
                mean: 0.0,
                stdev: std,
            },
        );
        let wpe = (&root / "wpe").var(
            "weight",
            &[config.n_positions, config.n_embd],
            Init::Randn {
                mean: 0.0,
                stdev: std,
            },
        );
        let h = &root / "h";
        let blocks = (0..config.n_layer as usize)
            .map(|i| Block::new(&h / i, config, i))
            .collect::<Result<Vec<_>, _>>()?;
        let ln_f = LayerNorm::new(&root / "ln_f", config);
        Ok(Gpt2 {
            vs,
            config: config.clone(),
            wte,
            wpe,
            blocks,
            ln_f,
            embd_pdrop: config.embd_pdrop,
        })
    }

    /// Loads a Hugging Face folder (`config.json`, `model.safetensors`).
    pub fn load(dir: impl AsRef<Path>, device: Device) -> Result<Self, Error> {
        let dir = dir.as_ref();
        let config = Gpt2Config::load(dir.join("config.json"))?;
        let mut model = Gpt2::new(&config, device)?;
        model.load_weights(dir.join("model.safetensors"))?;
        Ok(model)
    }

    /// Copies weights from a safetensors file with Hugging Face GPT-2 names, with or without
    /// the `transformer.` prefix; attention-mask buffers and a tied `lm_head.weight` are
    /// skipped. Every parameter must be present with its shape.
    pub fn load_weights(&mut self, path: impl AsRef<Path>) -> Result<(), Error> {
        self.load_weights_grown(path.as_ref(), false)
    }

    /// Loads a Hugging Face folder for fine-tuning with a tokenizer of `vocab_size` tokens:
    /// when that is more than the checkpoint has (added special tokens), the embedding
    /// grows and the new rows keep their fresh initialisation.
    pub fn load_for_vocab(
        dir: impl AsRef<Path>,
        vocab_size: i64,
        device: Device,
    ) -> Result<Self, Error> {
        let dir = dir.as_ref();
        let mut config = Gpt2Config::load(dir.join("config.json"))?;
        let grow = vocab_size > config.vocab_size;
        if grow {
            config.vocab_size = vocab_size;
        }
        let mut model = Gpt2::new(&config, device)?;
        model.load_weights_grown(&dir.join("model.safetensors"), grow)?;
        Ok(model)
    }

    fn load_weights_grown(&mut self, path: &Path, grow_vocab: bool) -> Result<(), Error> {
        let shown = path.display().to_string();
        if !path.is_file() {
            let bin = path.with_file_name("pytorch_model.bin");
            let hint = if bin.is_file() {
                " (only pytorch_model.bin is there: convert it to safetensors)"
            } else {
                ""
            };
            return Err(Error::Checkpoint {
                path: shown,
                message: format!("no such file{hint}"),
            });
        }
        let tensors = Tensor::read_safetensors(path).map_err(|e| Error::Checkpoint {
            path: shown.clone(),
            message: e.to_string(),
        })?;
        let mut vars = self.vs.variables();
        let mut seen = HashMap::new();
        let untied = self
            .config
            .extra
            .get("tie_word_embeddings")
            .and_then(|v| v.as_bool())
            == Some(false);
        for (name, tensor) in tensors {
            let key = if name.starts_with("transformer.") || name.starts_with("lm_head.") {
                name.clone()
            } else {
                format!("transformer.{name}")
            };
            if key.ends_with(".attn.bias") || key.ends_with(".attn.masked_bias") {
                continue;
            }
            if key == "lm_head.weight" {
                if untied {
                    return Err(Error::Unsupported(format!(
                        "{shown}: an LM head not tied to the token embedding"
                    )));
                }
                continue;
            }
            let Some(var) = vars.get_mut(&key) else {
                return Err(Error::Checkpoint {
                    path: shown,
                    message: format!("unexpected tensor `{name}`"),
                });
            };
            let grows = grow_vocab
                && key == "transformer.wte.weight"
                && var.size().len() == 2
                && tensor.size().len() == 2
                && var.size()[1] == tensor.size()[1]
                && var.size()[0] >= tensor.size()[0];
            if grows {
                let rows = tensor.size()[0];
                tch::no_grad(|| {
                    var.f_narrow(0, 0, rows)?
                        .f_copy_(&tensor.f_to_kind(var.kind())?)
                })?;
                seen.insert(key, ());
                continue;
            }
            // NaN or infinite weights decode garbage without a word: refuse them.
            if tensor.is_floating_point() && tensor.f_isfinite()?.f_all()?.f_int64_value(&[])? == 0
            {
                return Err(Error::Checkpoint {
                    path: shown,
                    message: format!("`{name}` holds NaN or infinite values"),
                });
            }
            if var.size() != tensor.size() {
                return Err(Error::Checkpoint {
                    path: shown,
                    message: format!(
                        "`{name}` has shape {:?}, the config wants {:?}",
                        tensor.size(),
                        var.size()
                    ),
                });
            }
            tch::no_grad(|| var.f_copy_(&tensor.f_to_kind(var.kind())?))?;
            seen.insert(key, ());
        }
        let mut missing: Vec<_> = vars.keys().filter(|k| !seen.contains_key(*k)).collect();
        missing.sort();
        if let Some(first) = missing.first() {
            return Err(Error::Checkpoint {
                path: shown,
                message: format!("missing tensor `{first}` ({} missing)", missing.len()),
            });
        }
        Ok(())
    }

    /// Saves `config.json` and `model.safetensors` (Hugging Face names, `format: pt`) in `dir`.
    pub fn save(&self, dir: impl AsRef<Path>) -> Result<(), Error> {
        let dir = dir.as_ref();
        std::fs::create_dir_all(dir).map_err(|e| Error::io(dir, e))?;
        self.config.save(dir.join("config.json"))?;
        save_tensors(&self.vs.variables(), dir.join("model.safetensors"))
    }

    /// The configuration.
    pub fn config(&self) -> &Gpt2Config {
        &self.config
    }

    /// The device the parameters are on.
    pub fn device(&self) -> Device {
        self.vs.device()
    }

    /// The parameter store (for optimisers).
    pub fn var_store(&self) -> &nn::VarStore {
        &self.vs
    }

    /// Number of parameters (the tied head counted once).
    pub fn num_parameters(&self) -> i64 {
        self.vs.variables().values().map(|t| t.numel() as i64).sum()
    }

    /// An empty cache for `batch` rows of up to `capacity` positions.
    pub fn new_cache(&self, batch: i64, capacity: i64) -> Result<KvCache, Error> {
        if capacity > self.config.n_positions {
            return Err(Error::Invalid(format!(
                "{capacity} positions asked, the model has {}",
                self.config.n_positions
            )));
        }
        let head_dim = self.config.n_embd / self.config.n_head;
        let opts = (self.wte.kind(), self.device());
        let layers = (0..self.config.n_layer)
            .map(|_| {
                Ok((
                    Tensor::f_zeros([batch, self.config.n_head, capacity, head_dim], opts)?,
                    Tensor::f_zeros([batch, self.config.n_head, capacity, head_dim], opts)?,
                ))
            })
            .collect::<Result<Vec<_>, Error>>()?;
        Ok(KvCache {
            layers,
            len: 0,
            capacity,
            valid: None,
            next_position: Tensor::f_zeros([batch], (Kind::Int64, self.device()))?,
        })
    }

    /// Logits `[B, T, vocab]` of a batch of equal-length sequences `[B, T]` (no cache).
    pub fn forward(&self, input_ids: &Tensor, train: bool) -> Result<Tensor, Error> {
        let hidden = self.hidden(input_ids, None, None, train)?;
        self.lm_head(&hidden)
    }

    /// Runs `input_ids` `[B, T]` through the model after what `cache` holds, appending their
    /// keys and values. `padding` `[B, T]` (bool or 0/1) marks real tokens; pass it for
    /// left-padded prompts and keep passing it (all ones) for later steps of that batch.
    /// Returns the last position's logits `[B, vocab]`.
    pub fn forward_cached(
        &self,
        input_ids: &Tensor,
        padding: Option<&Tensor>,
        cache: &mut KvCache,
    ) -> Result<Tensor, Error> {
        let hidden = self.hidden(input_ids, padding, Some(cache), false)?;
        let last = hidden.f_select(1, -1)?;
        self.lm_head(&last)
    }

    /// The final hidden states `[B, T, n_embd]` of a batch of equal-length sequences
    /// `[B, T]` (no cache), before the LM head: training applies the head only where
    /// there are targets.
    pub fn hidden_states(&self, input_ids: &Tensor, train: bool) -> Result<Tensor, Error> {
        self.hidden(input_ids, None, None, train)
    }

    /// Logits from hidden states (the LM head tied to the token embedding).
    pub fn lm_head(&self, hidden: &Tensor) -> Result<Tensor, Error> {
        Ok(hidden.f_linear::<Tensor>(&self.wte, None)?)
    }

    fn hidden(
        &self,
        input_ids: &Tensor,
        padding: Option<&Tensor>,
        mut cache: Option<&mut KvCache>,
        train: bool,
    ) -> Result<Tensor, Error> {
        let (b, t) = input_ids.size2()?;
        let device = self.device();
        let past = cache.as_ref().map_or(0, |c| c.len);
        if past + t > self.config.n_positions {
            return Err(Error::Invalid(format!(
                "sequence of {} positions, the model has {}",
                past + t,
                self.config.n_positions
            )));
        }
        if let Some(c) = cache.as_ref() {
            if c.remaining() < t {
                return Err(Error::Invalid(format!(
                    "cache full: {} positions left, {t} asked",
                    c.remaining()
                )));
            }
        }
        // Positions: counted over real tokens when there is padding.
        let mut mask = None;
        let positions = match cache.as_deref_mut() {
            None => Tensor::f_arange(t, (Kind::Int64, device))?.f_unsqueeze(0)?,
            Some(c) => {
                let real = match padding {
                    Some(p) => p.f_to_kind(Kind::Bool)?,
                    None => Tensor::f_ones([b, t], (Kind::Bool, device))?,
                };
                if padding.is_some() || c.valid.is_some() || (past > 0 && t > 1) {
                    let valid = match c.valid.take() {
                        Some(v) => v,
                        None => Tensor::f_ones([b, c.capacity], (Kind::Bool, device))?,
                    };
                    valid.f_narrow(1, past, t)?.f_copy_(&real)?;
                    mask = Some(attention_mask(&valid, past, t)?);
                    c.valid = Some(valid);
                }
                let counts = real.f_to_kind(Kind::Int64)?.f_cumsum(1, Kind::Int64)?;
                let pos = counts
                    .f_sub_scalar(1)?
                    .f_clamp_min(0)?
                    .f_add(&c.next_position.f_unsqueeze(1)?)?;
                c.next_position = c.next_position.f_add(&counts.f_select(1, -1)?)?;
                pos
            }
        };
        let x = Tensor::f_embedding(&self.wte, input_ids, -1, false, false)?.f_add(
            &Tensor::f_embedding(&self.wpe, &positions, -1, false, false)?,
        )?;
        let mut x = x.f_dropout(self.embd_pdrop, train)?;
        let view = AttentionView {
            past,
            mask: mask.as_ref(),
        };
        for (i, block) in self.blocks.iter().enumerate() {
            let layer_cache = cache.as_deref_mut().and_then(|c| c.layers.get_mut(i));
            x = block.forward(&x, &view, layer_cache, train)?;
        }
        if let Some(c) = cache {
            c.len += t;
        }
        self.ln_f.forward(&x)
    }
}

/// `[B, 1, T, past + T]`: query `i` (at `past + i`) sees key `j` when `j <= past + i` and `j`
/// is a real token; every query also sees itself so padded rows never go all-masked.
fn attention_mask(valid: &Tensor, past: i64, t: i64) -> Result<Tensor, Error> {
    let device = valid.device();
    let total = past + t;
    let keys = Tensor::f_arange(total, (Kind::Int64, device))?.f_unsqueeze(0)?;
    let queries = Tensor::f_arange_start(past, total, (Kind::Int64, device))?.f_unsqueeze(1)?;
    let causal = keys.f_le_tensor(&queries)?; // [T, total]
    let diagonal = keys.f_eq_tensor(&queries)?;
    let real = valid.f_narrow(1, 0, total)?.f_unsqueeze(1)?; // [B, 1, total]
    let allowed = causal
        .f_unsqueeze(0)?
        .f_logical_and(&real)?
        .f_logical_or(&diagonal.f_unsqueeze(0)?)?;
    Ok(allowed.f_unsqueeze(1)?)
}

/// Writes named tensors as safetensors (`format: pt` metadata, as `transformers` expects),
/// through a temporary file so a failed write leaves nothing half-written.
pub(crate) fn save_tensors(
    tensors: &HashMap<String, Tensor>,
    path: impl AsRef<Path>,
) -> Result<(), Error> {
    use safetensors::tensor::{Dtype, TensorView};
    let path = path.as_ref();
    let mut names: Vec<&String> = tensors.keys().collect();
    names.sort();
    let mut buffers = Vec::with_capacity(names.len());
    for name in &names {
        let t = tensors[*name]
            .f_detach()?
            .f_to_device(Device::Cpu)?
            .f_to_kind(Kind::Float)?
            .f_contiguous()?;
        let shape: Vec<usize> = t.size().iter().map(|&d| d as usize).collect();
        let values = Vec::<f32>::try_from(t.f_flatten(0, -1)?)?;
        let bytes: Vec<u8> = values.iter().flat_map(|v| v.to_le_bytes()).collect();
        buffers.push((name.to_string(), shape, bytes));
    }
    let views = buffers
        .iter()
        .map(|(name, shape, bytes)| {
            TensorView::new(Dtype::F32, shape.clone(), bytes)
                .map(|v| (name.clone(), v))
                .map_err(|e| Error::Checkpoint {
                    path: path.display().to_string(),
                    message: format!("{e:?}"),
                })
        })
        .collect::<Result<Vec<_>, _>>()?;
    let metadata = Some(HashMap::from([("format".to_string(), "pt".to_string())]));
    let bytes =
        safetensors::tensor::serialize(views, &metadata).map_err(|e| Error::Checkpoint {
            path: path.display().to_string(),
            message: format!("{e:?}"),
        })?;
    super::write_atomic(path, &bytes)
}
