#!/usr/bin/env python3
"""Hugging Face reference numbers for the GPT-2 tests (run with the venv's python).

  lm_reference.py make OUT_DIR
      Trains a small byte-level BPE on a few ALFRED-style texts, builds a small random
      GPT2LMHeadModel (seeded), saves both with `save_pretrained` into OUT_DIR/tiny-gpt2,
      and writes OUT_DIR/reference.json: for each text the ids Hugging Face's tokenizer
      gives, the logits of every position, and the ids of a greedy `generate` (with cache).

  lm_reference.py logits MODEL_DIR IDS_JSON
      Loads MODEL_DIR with GPT2LMHeadModel.from_pretrained and prints the logits of the ids
      (a JSON list of lists) as JSON: what `tests/lm/reference.rs` compares against live.
"""
import json
import os
import sys

TEXTS = [
    "put a washed apple on the table <BOS> 0.GotoLocation(countertop) 1.PickupObject(apple) "
    "2.GotoLocation(sinkbasin) 3.CleanObject(apple) 4.GotoLocation(diningtable) "
    "5.PutObject(apple,diningtable) <EOS>",
    "cool a mug and put it in the cabinet <SEP> fnk fridge <BOS> 0.GotoLocation(fridge)",
    "Examine the alarm clock under the lamp.",
]
PROMPT = "put a chilled mug in the coffee machine <BOS>"


def make(out_dir):
    import torch
    from tokenizers import Tokenizer, decoders, models, pre_tokenizers, processors, trainers
    from tokenizers import AddedToken
    from transformers import GPT2Config, GPT2LMHeadModel, PreTrainedTokenizerFast

    model_dir = os.path.join(out_dir, "tiny-gpt2")
    os.makedirs(model_dir, exist_ok=True)
    tok = Tokenizer(models.BPE())
    tok.pre_tokenizer = pre_tokenizers.ByteLevel(add_prefix_space=False)
    tok.decoder = decoders.ByteLevel()
    tok.post_processor = processors.ByteLevel(trim_offsets=True)
    specials = [AddedToken(t, lstrip=True, rstrip=True, special=True) for t in ("<SEP>", "<BOS>", "<EOS>")]
    trainer = trainers.BpeTrainer(
        vocab_size=300,
        min_frequency=2,
        special_tokens=specials,
        initial_alphabet=pre_tokenizers.ByteLevel.alphabet(),
        show_progress=False,
    )
    tok.train_from_iterator(TEXTS * 20, trainer=trainer)
    tok.save(os.path.join(model_dir, "tokenizer.json"))
    fast = PreTrainedTokenizerFast(tokenizer_file=os.path.join(model_dir, "tokenizer.json"))

    torch.manual_seed(0)
    config = GPT2Config(
        vocab_size=tok.get_vocab_size(),
        n_positions=128,
        n_embd=32,
        n_layer=2,
        n_head=4,
        bos_token_id=1,
        eos_token_id=2,
        # Wide initial weights give a peaked, varied random model (greedy decoding that
        # does not just repeat one token).
        initializer_range=0.3,
    )
    model = GPT2LMHeadModel(config).eval()
    # Random init leaves biases and LayerNorms at 0/1: perturb them so the test sees them.
    with torch.no_grad():
        for name, p in model.named_parameters():
            if name.endswith("bias") or ".ln_" in name or "ln_f" in name:
                p.add_(torch.randn_like(p) * 0.1)
    model.save_pretrained(model_dir, safe_serialization=True)

    cases = []
    for text in TEXTS:
        ids = fast(text)["input_ids"]
        with torch.no_grad():
            logits = model(torch.tensor([ids])).logits[0]
        # The last 40 positions keep the file small.
        first = max(0, len(ids) - 40)
        rows = [[round(v, 6) for v in row] for row in logits[first:].tolist()]
        cases.append({"text": text, "ids": ids, "logits_from": first, "logits": rows})
    prompt_ids = fast(PROMPT)["input_ids"]
    with torch.no_grad():
        out = model.generate(
            torch.tensor([prompt_ids]),
            attention_mask=torch.ones(1, len(prompt_ids), dtype=torch.long),
            max_new_tokens=20,
            do_sample=False,
            use_cache=True,
            eos_token_id=None,
            pad_token_id=0,
        )
    generated = out[0, len(prompt_ids):].tolist()
    import transformers

    reference = {
        "transformers": transformers.__version__,
        "torch": torch.__version__,
        "cases": cases,
        "greedy": {"prompt": PROMPT, "prompt_ids": prompt_ids, "new_ids": generated},
    }
    with open(os.path.join(out_dir, "reference.json"), "w") as f:
        json.dump(reference, f)


def logits(model_dir, ids_json):
    import torch
    from transformers import GPT2LMHeadModel

    model = GPT2LMHeadModel.from_pretrained(model_dir).eval()
    ids = json.loads(ids_json)
    with torch.no_grad():
        out = model(torch.tensor(ids)).logits
    json.dump(out.tolist(), sys.stdout)


if __name__ == "__main__":
    if len(sys.argv) == 3 and sys.argv[1] == "make":
        make(sys.argv[2])
    elif len(sys.argv) == 4 and sys.argv[1] == "logits":
        logits(sys.argv[2], sys.argv[3])
    else:
        sys.exit(__doc__)
