#!/usr/bin/env python3
"""Golden values of the Weibull wind: the first samples of a seed, computed
independently of the Rust code.

ChaCha20 block function written from RFC 8439, section 2.3 (quarter round, 20
rounds = 10 double rounds, add the input state), but with the original Bernstein
state layout the wind field documents: words 12-13 a 64-bit block counter, words
14-15 a 64-bit stream id (0). For a zero stream id and a counter below 2^32 this
is the RFC 8439 layout with a zero nonce, which the first check below uses.

Key = the seed as a little-endian u64 padded with zeros to 32 bytes.
Sample j takes keystream words 2j and 2j+1 (32-bit, little-endian) as the
little-endian u64 w = word[2j] | word[2j+1] << 32, U_j = (w >> 11) * 2^-53, and
v_j = c * (-ln(1 - U_j))^(1/k).

U_j is exact. v_j goes through math.log and ** (the C library's log and pow), so
it can differ by about one ulp from the Rust value on another platform.

Usage: python3 wind_seed1.py [seed [count [k c]]]   (defaults 1, 8, 4.5065, 13.1485)
"""

import math
import sys

MASK = 0xFFFFFFFF
SIGMA = (0x61707865, 0x3320646E, 0x79622D32, 0x6B206574)  # "expand 32-byte k"


def rotl(x, n):
    return ((x << n) | (x >> (32 - n))) & MASK


def quarter_round(s, a, b, c, d):
    s[a] = (s[a] + s[b]) & MASK
    s[d] = rotl(s[d] ^ s[a], 16)
    s[c] = (s[c] + s[d]) & MASK
    s[b] = rotl(s[b] ^ s[c], 12)
    s[a] = (s[a] + s[b]) & MASK
    s[d] = rotl(s[d] ^ s[a], 8)
    s[c] = (s[c] + s[d]) & MASK
    s[b] = rotl(s[b] ^ s[c], 7)


def chacha20_block(key, counter, stream=0):
    """The 16 keystream words of block `counter` (64-bit) for a 32-byte key."""
    state = list(SIGMA)
    state += [int.from_bytes(key[4 * i:4 * i + 4], "little") for i in range(8)]
    state += [counter & MASK, counter >> 32, stream & MASK, stream >> 32]
    work = state[:]
    for _ in range(10):
        quarter_round(work, 0, 4, 8, 12)
        quarter_round(work, 1, 5, 9, 13)
        quarter_round(work, 2, 6, 10, 14)
        quarter_round(work, 3, 7, 11, 15)
        quarter_round(work, 0, 5, 10, 15)
        quarter_round(work, 1, 6, 11, 12)
        quarter_round(work, 2, 7, 8, 13)
        quarter_round(work, 3, 4, 9, 14)
    return [(w + s) & MASK for w, s in zip(work, state)]


def seed_key(seed):
    return seed.to_bytes(8, "little") + bytes(24)


def u64_word(seed, j):
    """The little-endian u64 of keystream words 2j, 2j+1."""
    block = chacha20_block(seed_key(seed), (2 * j) // 16)
    i = (2 * j) % 16
    return block[i] | (block[i + 1] << 32)


def uniform(seed, j):
    return (u64_word(seed, j) >> 11) * 2.0**-53


def sample(seed, j, k, c):
    return c * (-math.log(1.0 - uniform(seed, j))) ** (1.0 / k)


def self_check():
    # RFC 8439 A.1 test vector #1: all-zero key, nonce and counter.
    first = bytes().join(w.to_bytes(4, "little") for w in chacha20_block(bytes(32), 0))
    assert first[:16].hex() == "76b8e0ada0f13d90405d6ae55386bd28", first.hex()
    # RFC 8439 2.3.2: key 00..1f, nonce 00:00:00:09:00:00:00:4a:00:00:00:00,
    # block counter 1. In the 64/64 layout: counter = 1 | 0x09000000 << 32,
    # stream = 0x4a000000.
    key = bytes(range(32))
    words = chacha20_block(key, 1 | (0x09000000 << 32), 0x4A000000)
    assert words[:4] == [0xE4E7F110, 0x15593BD1, 0x1FDD0F50, 0xC47120A3], [hex(w) for w in words]


def main():
    self_check()
    seed = int(sys.argv[1]) if len(sys.argv) > 1 else 1
    count = int(sys.argv[2]) if len(sys.argv) > 2 else 8
    k = float(sys.argv[3]) if len(sys.argv) > 3 else 4.5065
    c = float(sys.argv[4]) if len(sys.argv) > 4 else 13.1485
    print(f"# seed {seed}, k = {k!r}, c = {c!r}")
    print(f"# uniform(0, 0) = {uniform(0, 0)!r} (w = {u64_word(0, 0):#018x})")
    print("# j, w (hex), U_j, v_j")
    for j in range(count):
        print(f"{j}, {u64_word(seed, j):#018x}, {uniform(seed, j):.17g}, {sample(seed, j, k, c):.17g}")


if __name__ == "__main__":
    main()
