"""Small seed inputs for the fuzz targets, cut from the shared fixtures (never copied into the
project): BVH files cut to their hierarchy and a few frames, TRC files cut to their header and a few frames, C3D files cut to a few frames with
the header's last frame moved to match (every processor type and number format)."""

import pathlib
import struct
import sys

FRAMES = 3


def bvh_seeds(fixtures, out):
    for path in sorted((fixtures / "mocap").glob("*.bvh")):
        text = path.read_bytes()
        head, _, motion = text.partition(b"MOTION")
        lines = motion.splitlines(keepends=True)
        # After MOTION: its line end, Frames:, Frame Time:, then the frames.
        frames = [b"Frames: %d\n" % FRAMES] + lines[2 : 3 + FRAMES]
        (out / path.name).write_bytes(head + b"MOTION" + lines[0] + b"".join(frames))


def trc_seeds(fixtures, out):
    for path in sorted((fixtures / "markers").glob("*.trc")):
        lines = path.read_bytes().splitlines(keepends=True)
        # Five header lines, then the data (a blank line may sit between).
        head = lines[: 6 + FRAMES]
        # The third line's NumFrames and OrigNumFrames (the third and last fields) to match.
        fields = head[2].rstrip(b"\r\n").split(b"\t")
        fields[2] = fields[-1] = str(FRAMES).encode()
        head[2] = b"\t".join(fields) + b"\n"
        (out / path.name).write_bytes(b"".join(head))
        # The same in metres with one field emptied: units and gaps.
        text = b"".join(head).replace(b"\tmm\t", b"\tm\t", 1)
        rows = text.split(b"\n")
        if len(rows) > 7:
            cells = rows[-2].split(b"\t")
            if len(cells) > 4:
                cells[3] = b""
                rows[-2] = b"\t".join(cells)
        (out / ("m-gap-" + path.name)).write_bytes(b"\n".join(rows))


def c3d_seeds(fixtures, out, max_len):
    paths = sorted((fixtures / "markers").glob("**/*.c3d"))
    for path in paths:
        data = bytearray(path.read_bytes())
        parameter_block = data[0]
        processor = data[(parameter_block - 1) * 512 + 3]
        order = ">" if processor == 86 else "<"
        word = lambda n: struct.unpack_from(order + "H", data, 2 * (n - 1))[0]
        points, analog, first = word(2), word(3), word(4)
        # The scale's sign says float (negative) or integer data; its sign bit's byte depends
        # on the processor (Intel: last byte; DEC: second; SGI: first).
        sign_byte = {84: 15, 85: 13, 86: 12}[processor]
        is_float = data[sign_byte] & 0x80
        size = 4 if is_float else 2
        start = (word(9) - 1) * 512
        frame = (4 * points + analog) * size
        frames = min(FRAMES, (max_len - start) // frame)
        if frames < 1:
            print(f"skipped {path.name}: one frame ends past {max_len} bytes", file=sys.stderr)
            continue
        length = start + frames * frame
        struct.pack_into(order + "H", data, 8, first + frames - 1)
        (out / path.name).write_bytes(bytes(data[:length]))


def main():
    kind, fixtures, out, max_len = sys.argv[1], pathlib.Path(sys.argv[2]), pathlib.Path(sys.argv[3]), int(sys.argv[4])
    out.mkdir(parents=True, exist_ok=True)
    if kind == "bvh":
        bvh_seeds(fixtures, out)
    elif kind == "trc":
        trc_seeds(fixtures, out)
    else:
        c3d_seeds(fixtures, out, max_len)
    print(f"{len(list(out.iterdir()))} inputs in {out}")


main()
