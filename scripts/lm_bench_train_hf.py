#!/usr/bin/env python3
"""Plain PyTorch side of the training rows of `cargo bench --features lm --bench lm`.

  lm_bench_train_hf.py N_LAYER N_HEAD N_EMBD VOCAB N_POSITIONS PROMPT_LEN BATCH THREADS SECONDS

The same model (a random GPT2LMHeadModel of that shape, dropout 0.1), the same synthetic
samples as the Rust side (2048 of PROMPT_LEN prompt tokens and 30 to 49 plan tokens,
ids `(i * 31 + j * 17) % VOCAB`), batches of BATCH samples of similar length padded to
the longest, the loss on the plan tokens only, AdamW (lr 1e-3, betas 0.9/0.98, weight
decay 0.01 on matrices), the gradient norm clipped to 1. Trains for SECONDS after one
warm-up step with THREADS CPU threads; prints JSON {"tokens_per_second", "steps"},
counting input tokens without padding as the Rust trainer does.
"""
import json
import random
import sys
import time

import torch
from transformers import GPT2Config, GPT2LMHeadModel


def samples(prompt_len, vocab):
    out = []
    for i in range(2048):
        n = prompt_len + 30 + i % 20
        out.append([(i * 31 + j * 17) % vocab for j in range(n)])
    return out


def batches(data, batch, seed):
    order = list(range(len(data)))
    random.Random(seed).shuffle(order)
    order.sort(key=lambda i: len(data[i]))
    chunks = [order[k:k + batch] for k in range(0, len(order), batch)]
    random.Random(seed + 1).shuffle(chunks)
    return chunks


def main():
    n_layer, n_head, n_embd, vocab, n_positions, prompt_len, batch, threads = map(int, sys.argv[1:9])
    seconds = float(sys.argv[9])
    torch.set_num_threads(threads)
    torch.manual_seed(0)
    config = GPT2Config(
        vocab_size=vocab, n_positions=n_positions, n_embd=n_embd, n_layer=n_layer, n_head=n_head,
        bos_token_id=0, eos_token_id=0,
    )
    model = GPT2LMHeadModel(config).train()
    decay = [p for n, p in model.named_parameters() if p.dim() >= 2 and "wte" not in n and "wpe" not in n]
    rest = [p for n, p in model.named_parameters() if not (p.dim() >= 2 and "wte" not in n and "wpe" not in n)]
    optimizer = torch.optim.AdamW(
        [{"params": decay, "weight_decay": 0.01}, {"params": rest, "weight_decay": 0.0}],
        lr=1e-3,
        betas=(0.9, 0.98),
    )
    data = samples(prompt_len, vocab)

    def step(rows):
        seqs = [data[i] for i in rows]
        length = max(len(s) - 1 for s in seqs)
        inputs = torch.zeros((len(seqs), length), dtype=torch.long)
        labels = torch.full((len(seqs), length), -100, dtype=torch.long)
        tokens = 0
        for r, s in enumerate(seqs):
            n = len(s) - 1
            tokens += n
            inputs[r, :n] = torch.tensor(s[:n])
            labels[r, prompt_len - 1:n] = torch.tensor(s[prompt_len:n + 1])
        logits = model(inputs).logits
        loss = torch.nn.functional.cross_entropy(logits.view(-1, vocab), labels.view(-1), ignore_index=-100)
        optimizer.zero_grad(set_to_none=True)
        loss.backward()
        torch.nn.utils.clip_grad_norm_(model.parameters(), 1.0)
        optimizer.step()
        return tokens

    plan = batches(data, batch, 0)
    step(plan[0])  # warm-up
    tokens, steps, k = 0, 0, 1
    start = time.perf_counter()
    while time.perf_counter() - start < seconds:
        if k == len(plan):
            plan, k = batches(data, batch, steps + 2), 0
        tokens += step(plan[k])
        k += 1
        steps += 1
    elapsed = time.perf_counter() - start
    json.dump({"tokens_per_second": tokens / elapsed, "steps": steps, "threads": threads}, sys.stdout)


if __name__ == "__main__":
    main()
