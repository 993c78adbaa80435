#!/usr/bin/env python3
"""Draws testbeds/kirke1998-dotted.txt from testbeds/kirke1998.txt.

kirke1998-dotted: the thesis's testbed (section 4.1) with its cues "dotted around
the space" as free-standing blocks, a second reading of Figure 1.0 beside kirke1998.
The same 93 x 33 world, outer wall, obstacle structures and start line as kirke1998,
and the same 60 cues (letters A-O in red, green, yellow and blue), but each cue is
taken out of its structure or the outer wall (its cell becomes obstacle, so every
structure keeps its outline) and set down as a block standing free: the cue alone
(four approach cells), or with one obstacle cell beside it (three), or with two, in
a bar or an L (two). The block kinds go round 4, 3, 2, 2 approach cells cue by cue.
Blocks stand two or more free cells from each other, one or more from any structure
and the outer wall, and below the four free rows of the start line, so every approach
cell is free, no two cues share one and the free space stays in one piece. Positions
are drawn by Python's random.Random(1998), in kirke1998's reading order of the cues.
Made by `python3 testbeds/make-dotted.py > testbeds/kirke1998-dotted.txt` from the
repository's root; the committed file is the definition. The format is in
docs/testbed-format.md.
"""
import random
import sys

W, H = 93, 33
TOP = 5  # rows 0-4 are the wall and the start line's free rows

def read(path):
    lines = [l.rstrip('\n') for l in open(path)]
    i = lines.index('map:')
    j = lines.index('colours:')
    return lines[i + 1:j], lines[j + 1:j + 1 + (j - i - 1)]

def main():
    rows, colours = read('testbeds/kirke1998.txt')
    grid = [list(r) for r in rows]
    cues = []  # (letter, colour) in reading order
    for y in range(H):
        for x in range(W):
            c = grid[y][x]
            if 'A' <= c <= 'Z':
                cues.append((c, colours[y][x]))
                grid[y][x] = '#'
    assert len(cues) == 60
    wall = [[grid[y][x] == '#' for x in range(W)] for y in range(H)]
    blocks = [[False] * W for _ in range(H)]
    rng = random.Random(1998)
    # Offsets of the obstacle cells of each kind of block, relative to the cue.
    kinds = {
        4: [[]],
        3: [[(1, 0)], [(-1, 0)], [(0, 1)], [(0, -1)]],
        2: [[(1, 0), (-1, 0)], [(0, 1), (0, -1)], [(1, 0), (0, 1)],
            [(-1, 0), (0, 1)], [(1, 0), (0, -1)], [(-1, 0), (0, -1)]],
    }
    order = [4, 3, 2, 2]
    out_colours = [['.'] * W for _ in range(H)]
    for n, (letter, colour) in enumerate(cues):
        approaches = order[n % 4]
        for _ in range(100000):
            x = rng.randrange(1, W - 1)
            y = rng.randrange(TOP, H - 1)
            shape = rng.choice(kinds[approaches])
            cells = [(x, y)] + [(x + dx, y + dy) for dx, dy in shape]
            # Two free cells between cue blocks, one between a block and a structure
            # or the wall: nothing within Chebyshev distance 2 and 1.
            if all(2 <= cx < W - 2 and TOP <= cy < H - 2 for cx, cy in cells) and not any(
                    blocks[cy + dy][cx + dx] or (abs(dx) < 2 and abs(dy) < 2 and wall[cy + dy][cx + dx])
                    for cx, cy in cells for dy in range(-2, 3) for dx in range(-2, 3)):
                break
        else:
            sys.exit(f'no room for cue {n}')
        grid[y][x] = letter
        out_colours[y][x] = colour
        for cx, cy in cells[1:]:
            grid[cy][cx] = '#'
        for cx, cy in cells:
            blocks[cy][cx] = True
    print(__doc__.split('\n\n', 1)[1].strip().replace('\n', '\n; ').join(['; ', '']))
    print('name: kirke1998-dotted')
    print('map:')
    for r in grid:
        print(''.join(r))
    print('colours:')
    for r in out_colours:
        print(''.join(r))

main()
