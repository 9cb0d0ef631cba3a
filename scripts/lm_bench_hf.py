#!/usr/bin/env python3
"""Hugging Face side of `cargo bench --features lm --bench lm`.

  lm_bench_hf.py N_LAYER N_HEAD N_EMBD VOCAB N_POSITIONS PROMPT_LEN NEW_TOKENS REPEATS

Builds a random GPT2LMHeadModel of that shape on the CPU and times greedy `generate` with
its key/value cache (NEW_TOKENS new tokens after a PROMPT_LEN-token prompt, no early
stop); prints JSON {"seconds": [...], "tokens_per_second": median}.
"""
import json
import statistics
import sys
import time

import torch
from transformers import GPT2Config, GPT2LMHeadModel


def main():
    n_layer, n_head, n_embd, vocab, n_positions, prompt_len, new_tokens, repeats = map(int, sys.argv[1:9])
    torch.manual_seed(0)
    config = GPT2Config(vocab_size=vocab, n_positions=n_positions, n_embd=n_embd, n_layer=n_layer, n_head=n_head)
    model = GPT2LMHeadModel(config).eval()
    prompt = torch.randint(0, vocab, (1, prompt_len))
    mask = torch.ones_like(prompt)
    kwargs = dict(
        attention_mask=mask,
        max_new_tokens=new_tokens,
        min_new_tokens=new_tokens,
        do_sample=False,
        use_cache=True,
        pad_token_id=0,
    )
    with torch.inference_mode():
        model.generate(prompt, **kwargs)  # warm-up
        seconds = []
        for _ in range(repeats):
            start = time.perf_counter()
            out = model.generate(prompt, **kwargs)
            seconds.append(time.perf_counter() - start)
            assert out.shape[1] == prompt_len + new_tokens
    median = statistics.median(seconds)
    json.dump({"seconds": seconds, "tokens_per_second": new_tokens / median, "threads": torch.get_num_threads()}, sys.stdout)


if __name__ == "__main__":
    main()
