#!/usr/bin/python3
"""Injects bad frames onto the bus during a HIL dig, as a faulty node would. After each genuine
command (every 10 ms) one round:
  - a copy of that command and of the latest encoder frame with a flipped CRC bit (bad CRC);
  - the command and the latest encoder frame sent again (their alive counters repeat: stale);
  - frames with identifiers no node expects, inside each side's listening block (foreign ID).
Only frames whose counter is provably stale are replayed, the latest ones, after draining the
receive queue so that they are the latest: an *old* frame whose counter happens to look fresh
cannot be told from a genuine one by a 4-bit alive counter (E2E protects against faults, not
attacks), so it is not a "stale counter" case.
Usage: inject_bad_frames.py IFACE   (runs until killed; prints what it sent)"""
import socket
import struct
import sys

FRAME = struct.Struct("<IB3x8s")
FILTER = struct.Struct("<II")
ENCODER, COMMAND = 0x181, 0x100


def main():
    iface = sys.argv[1] if len(sys.argv) > 1 else "vcan0"
    s = socket.socket(socket.AF_CAN, socket.SOCK_RAW, socket.CAN_RAW)
    s.setsockopt(socket.SOL_CAN_RAW, socket.CAN_RAW_FILTER,
                 b"".join(FILTER.pack(i, socket.CAN_SFF_MASK) for i in (ENCODER, COMMAND)))
    s.bind((iface,))

    def send(can_id, data):
        s.send(FRAME.pack(can_id, len(data), data.ljust(8, b"\0")))

    def corrupted(data):
        bad = bytearray(data)
        bad[0] ^= 0x10  # the CRC byte
        return bytes(bad)

    encoders = []
    sent = {"bad_crc": 0, "stale": 0, "foreign": 0}
    rounds = 0
    try:
        while True:
            can_id, dlc, data = FRAME.unpack(s.recv(16))
            data = data[:dlc]
            if can_id == ENCODER:
                encoders = (encoders + [data])[-3:]
                continue
            if can_id != COMMAND or len(encoders) < 3:
                continue
            # Catch up with the bus first: what is replayed must be the latest of its kind.
            s.setblocking(False)
            try:
                while True:
                    can_id, dlc, newer = FRAME.unpack(s.recv(16))
                    if can_id == ENCODER:
                        encoders = (encoders + [newer[:dlc]])[-3:]
                    elif can_id == COMMAND:
                        data = newer[:dlc]
            except BlockingIOError:
                pass
            s.setblocking(True)
            rounds += 1
            send(COMMAND, corrupted(data))
            send(ENCODER, corrupted(encoders[-1]))
            sent["bad_crc"] += 2
            send(COMMAND, data)           # counter repeats
            send(ENCODER, encoders[-1])   # counter repeats (or is behind, if newer ones went by)
            sent["stale"] += 2
            send(0x1A5, b"\x00\x01\x02\x03")  # in the controller's block, no such message
            send(0x0F0, b"\x10\x20")          # in the plant's block, no such message
            sent["foreign"] += 2
            if rounds % 50 == 0:
                print(f"round {rounds}: {sent}", flush=True)
    except KeyboardInterrupt:
        pass
    finally:
        print(f"{rounds} rounds: {sent}", flush=True)


if __name__ == "__main__":
    main()
