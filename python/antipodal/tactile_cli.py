"""The tactile subcommands. ``antipodal tactile-demo``: design the illustrative plan, simulate one
sampling period with chosen contacts, decode it, print true vs decoded contacts, and draw the
figure (``--save-capture`` also writes the period as a capture with its calibration file).
``antipodal tactile-decode CAPTURE --calibration CAL.json``: decode a capture (.wav, .npy, .csv;
docs/tactile-capture.md), one window as one reading, a longer one frame by frame."""

from __future__ import annotations

import argparse
import json
import sys
from pathlib import Path
from typing import Any, Dict, List, Optional, Tuple

from .errors import AntipodalError

EXIT_FAILURE = 1
EXIT_USAGE = 2


class _SaveError(OSError):
    """The capture or its calibration file could not be written."""


def _parse_contacts(text: str) -> List[Tuple[int, float]]:
    """'2:0.3,5:0.8' -> [(2, 0.3), (5, 0.8)]; '' or 'none' -> []."""
    text = text.strip()
    if text.lower() in ("", "none"):
        return []
    out = []
    for part in text.split(","):
        try:
            label, pos = part.split(":")
            out.append((int(label), float(pos)))
        except ValueError:
            raise AntipodalError(f"bad contact '{part}': write contacts as LABEL:POSITION[,LABEL:POSITION...], e.g. 2:0.3,5:0.8") from None
    return out


def _bits(text: str) -> Optional[int]:
    if text.lower() in ("none", "ideal"):
        return None
    try:
        return int(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"--adc-bits must be an integer or 'none', got '{text}'") from None


def add_parser(subparsers: Any) -> argparse.ArgumentParser:
    """Registers ``tactile-demo``."""
    p = subparsers.add_parser(
        "tactile-demo",
        help="LC-resonance tactile skin: design, simulate, decode and draw one sampling period",
        description="Design the illustrative 8-element plan (docs/tactile-model.md §6) or one fitted to a band, "
        "simulate one sampling period with the given contacts, decode it, and draw the line spectrum "
        "and the decoded contacts on the joint cover.",
    )
    p.add_argument("--contacts", default="2:0.3,5:0.8", help="contacts LABEL:POSITION,... (default 2:0.3,5:0.8)")
    p.add_argument("--adc-bits", type=_bits, default=12, help="ADC bits, or 'none' for ideal (default 12)")
    p.add_argument("--seed", type=int, default=7, help="noise seed (default 7)")
    p.add_argument("--array-seed", type=int, default=1, help="component tolerance seed (default 1)")
    p.add_argument("--tolerance", type=float, default=0.02, help="component tolerance (default 0.02)")
    p.add_argument("--settle", type=float, default=2e-3, help="settle time in s (default 2e-3)")
    p.add_argument("--window", type=float, default=5e-3, help="window in s (default 5e-3)")
    p.add_argument("--n", type=int, default=8, help="number of elements (default 8)")
    p.add_argument("--f-min", type=float, default=10e3, help="lowest resonance in Hz (default 10e3)")
    p.add_argument("--ratio", type=float, default=1.3, help="frequency ratio (default 1.3)")
    p.add_argument("--inductance", type=float, default=10e-3, help="inductance in H (default 10e-3)")
    p.add_argument("--design", action="store_true", help="use the designer: as many elements as fit up to --f-max")
    p.add_argument("--f-max", type=float, default=63e3, help="highest resonance for --design (default 63e3)")
    p.add_argument("--theta1", type=float, default=0.0, help="joint angle 1 in rad")
    p.add_argument("--theta2", type=float, default=0.0, help="joint angle 2 in rad")
    p.add_argument("--out", type=Path, default=Path("tactile-demo"), help="figure directory (default tactile-demo)")
    p.add_argument("--no-plot", action="store_true", help="do not draw the figure")
    p.add_argument("--json", action="store_true", help="print one JSON document instead of the table")
    p.add_argument(
        "--save-capture",
        type=Path,
        metavar="CAPTURE",
        help="also write the simulated period as a capture (.wav, .npy or .csv) and its calibration file CAPTURE.cal.json",
    )
    p.set_defaults(command="tactile-demo", func=run)
    add_decode_parser(subparsers)
    return p


def add_decode_parser(subparsers: Any) -> argparse.ArgumentParser:
    """Registers ``tactile-decode``."""
    p = subparsers.add_parser(
        "tactile-decode",
        help="decode a tactile capture (.wav, .npy, .csv) with a calibration file",
        description="Decode a capture of the tactile line with a calibration file (docs/tactile-capture.md): "
        "a capture of one window is one reading; a longer one is decoded frame by frame (sliding frames of "
        "--window seconds every --hop seconds) with the contacts that appear and leave.",
    )
    p.add_argument("capture", type=Path, metavar="CAPTURE", help="the capture: .wav (PCM), .npy (float volts) or .csv (volts, # sample_rate_hz header)")
    p.add_argument("--calibration", type=Path, required=True, metavar="CAL.json", help="the calibration file")
    p.add_argument("--sample-rate", type=float, default=None, help="sample rate in Hz (needed for .npy unless the calibration file gives it)")
    p.add_argument("--t0", type=float, default=None, help="time of the first sample on the drive's time base, s")
    p.add_argument("--full-scale", type=float, default=None, help="ADC range +-V that scales a .wav's codes")
    p.add_argument("--window", type=float, default=None, help="frame length in s (default: the calibration file's)")
    p.add_argument("--hop", type=float, default=None, help="time between frame starts in s (default: the window)")
    p.add_argument("--ring-up", dest="ring_up", action="store_true", default=None, help="model the ring-up of contacts closed at t = 0")
    p.add_argument("--no-ring-up", dest="ring_up", action="store_false", help="do not model the ring-up")
    p.add_argument("--no-refine", action="store_true", help="skip the maximum-likelihood refinement")
    p.add_argument("--theta1", type=float, default=0.0, help="joint angle 1 in rad")
    p.add_argument("--theta2", type=float, default=0.0, help="joint angle 2 in rad")
    p.add_argument("--json", action="store_true", help="print one JSON document instead of the table")
    p.set_defaults(command="tactile-decode", func=run)
    return p


def _contact_dict(c: Any) -> Dict[str, Any]:
    return {
        "label": c.label,
        "position": c.position,
        "point": list(c.point),
        "confidence": c.confidence,
        "ambiguity": c.ambiguity,
    }


def decode(args: argparse.Namespace) -> Dict[str, Any]:
    """Runs ``tactile-decode`` and returns its results as a plain dict (raises AntipodalError, a ValueError, on bad input)."""
    from . import tactile as tt

    res = tt.decode_capture(
        args.capture,
        args.calibration,
        sample_rate=args.sample_rate,
        t0=args.t0,
        full_scale=args.full_scale,
        window=args.window,
        hop=args.hop,
        refine=not args.no_refine,
        ring_up=args.ring_up,
        angles=(args.theta1, args.theta2),
    )
    out: Dict[str, Any] = {
        "capture": str(args.capture),
        "mode": res["mode"],
        "sample_rate": res["sample_rate"],
        "t0": res["t0"],
        "samples": res["samples"],
    }
    if res["mode"] == "reading":
        out["contacts"] = [_contact_dict(c) for c in res["contacts"]]
    else:
        out["window"] = res["window"]
        out["hop"] = res["hop"]
        out["latency_bound"] = res["latency_bound"]
        out["frames"] = [
            {
                "index": f["index"],
                "start": f["start"],
                "end": f["end"],
                "appeared": list(f["appeared"]),
                "left": list(f["left"]),
                "contacts": [_contact_dict(c) for c in f["contacts"]],
            }
            for f in res["frames"]
        ]
    return out


def _decode_table(res: Dict[str, Any]) -> str:
    head = f"{res['capture']}: {res['samples']} samples at {res['sample_rate']:g} Hz from t0 = {res['t0']:g} s"

    def row(c: Dict[str, Any]) -> str:
        pt = "(" + ", ".join(f"{v:+.4f}" for v in c["point"]) + ")"
        amb = "" if c["ambiguity"] == "single" else "  several contacts on strip"
        return f"{c['label']:5d}  {c['position']:9.4f}  {c['confidence']:10.3f}  {pt}{amb}"

    lines = [head]
    if res["mode"] == "reading":
        lines.append(f"{'label':>5}  {'position':>9}  {'confidence':>10}  point (m)")
        lines.extend(row(c) for c in res["contacts"])
        if not res["contacts"]:
            lines.append("no contact")
        return "\n".join(lines)
    lines[0] += f"; {len(res['frames'])} frames of {res['window'] * 1e3:g} ms every {res['hop'] * 1e3:g} ms (latency <= {res['latency_bound'] * 1e3:g} ms + compute)"
    lines.append(f"{'frame':>5}  {'end (ms)':>9}  contacts (label:position)  events")
    for f in res["frames"]:
        cs = " ".join(f"{c['label']}:{c['position']:.3f}" for c in f["contacts"]) or "-"
        ev = " ".join([f"+{x}" for x in f["appeared"]] + [f"-{x}" for x in f["left"]])
        lines.append(f"{f['index']:5d}  {f['end'] * 1e3:9.3f}  {cs:<25}  {ev}")
    return "\n".join(lines)


def demo(args: argparse.Namespace) -> Dict[str, Any]:
    """Runs the demo and returns its results as a plain dict (raises AntipodalError, a ValueError, on bad input)."""
    from . import tactile as tt

    contacts = _parse_contacts(args.contacts)
    if args.design:
        plan = tt.FrequencyPlan.design(
            f_min=args.f_min,
            f_max=args.f_max,
            inductance=args.inductance,
            tolerance=args.tolerance,
            settle=args.settle,
            window=args.window,
        )
    else:
        plan = tt.FrequencyPlan.geometric(n=args.n, f_min=args.f_min, ratio=args.ratio, inductance=args.inductance)
    arr = tt.SensorArray(plan, tolerance=args.tolerance, seed=args.array_seed)
    cal = arr.calibrate()
    reading = arr.simulate(
        contacts,
        settle=args.settle,
        window=args.window,
        adc_bits=args.adc_bits,
        seed=args.seed,
        theta1=args.theta1,
        theta2=args.theta2,
    )
    decoded = tt.Decoder(cal).decode(reading)
    saved = None
    if args.save_capture is not None:
        try:
            cap = tt.write_capture(args.save_capture, reading)
            cal_path = cap.with_name(cap.name + ".cal.json")
            tt.write_calibration(cal_path, cal, reading)
        except OSError as e:
            raise _SaveError(e.errno, e.strerror or str(e)) from None
        saved = {"capture": str(cap), "calibration": str(cal_path)}
    figure = None
    if not args.no_plot:
        figure = args.out / "tactile-demo.png"
        fig = tt.plot(
            arr,
            reading,
            decoded,
            figure,
            true_contacts=contacts,
            title=f"{len(plan)} elements, {args.adc_bits or 'ideal'}-bit ADC, settle {args.settle * 1e3:g} ms, window {args.window * 1e3:g} ms",
        )
        import matplotlib.pyplot as plt

        plt.close(fig)
    truth = {label: pos for label, pos in contacts}
    return {
        "elements": len(plan),
        "frequencies": [float(f) for f in plan.frequencies],
        "design": plan.report,
        "true": [{"label": lab, "position": pos} for lab, pos in contacts],
        "decoded": [
            {
                "label": c.label,
                "position": c.position,
                "point": list(c.point),
                "confidence": c.confidence,
                "ambiguity": c.ambiguity,
                "error": (c.position - truth[c.label]) if c.label in truth else None,
            }
            for c in decoded
        ],
        "missed": sorted(set(truth) - {c.label for c in decoded}),
        "false": sorted({c.label for c in decoded} - set(truth)),
        "figure": None if figure is None else str(figure),
        "saved": saved,
    }


def _table(res: Dict[str, Any]) -> str:
    f = res["frequencies"]
    lines = [f"{res['elements']} elements, {f[0] / 1e3:.2f} .. {f[-1] / 1e3:.2f} kHz"]
    lines.append(f"{'label':>5}  {'true x':>8}  {'decoded x':>9}  {'error':>9}  {'confidence':>10}  point (m)")
    dec = {d["label"]: d for d in res["decoded"]}
    tru = {t["label"]: t["position"] for t in res["true"]}
    for lab in sorted(set(dec) | set(tru)):
        t = f"{tru[lab]:8.4f}" if lab in tru else f"{'-':>8}"
        if lab in dec:
            d = dec[lab]
            err = f"{d['error']:+9.5f}" if d["error"] is not None else f"{'false':>9}"
            pt = "(" + ", ".join(f"{v:+.4f}" for v in d["point"]) + ")"
            amb = "" if d["ambiguity"] == "single" else "  several contacts on strip"
            lines.append(f"{lab:5d}  {t}  {d['position']:9.4f}  {err}  {d['confidence']:10.3f}  {pt}{amb}")
        else:
            lines.append(f"{lab:5d}  {t}  {'missed':>9}")
    if res["figure"]:
        lines.append(f"wrote {res['figure']}")
    if res.get("saved"):
        lines.append(f"wrote {res['saved']['capture']} and {res['saved']['calibration']}")
    return "\n".join(lines)


def run(args: argparse.Namespace) -> int:
    """Runs ``tactile-demo`` or ``tactile-decode``; bad input prints one line on stderr and
    returns 2, a figure that cannot be written one line and 1."""
    if getattr(args, "command", "") == "tactile-decode":
        try:
            res = decode(args)
        except ValueError as e:
            print(f"antipodal: error: {' '.join(str(e).split())}", file=sys.stderr)
            return EXIT_USAGE
        print(json.dumps(res, indent=2) if args.json else _decode_table(res))
        return 0
    try:
        res = demo(args)
    except ValueError as e:
        print(f"antipodal: error: {' '.join(str(e).split())}", file=sys.stderr)
        return EXIT_USAGE
    except OSError as e:
        where = f"the capture to {args.save_capture}" if isinstance(e, _SaveError) else f"the figure to {args.out}"
        print(f"antipodal: error: cannot write {where}: {e.strerror or e}", file=sys.stderr)
        return EXIT_FAILURE
    if args.json:
        print(json.dumps(res, indent=2))
    else:
        print(_table(res))
    return 0


def main(argv: Optional[List[str]] = None) -> int:
    """Stand-alone entry point (``python -m antipodal.tactile_cli``)."""
    parser = argparse.ArgumentParser(prog="antipodal")
    sub = parser.add_subparsers(dest="command", required=True)
    add_parser(sub)
    args = parser.parse_args(argv)
    return run(args)


if __name__ == "__main__":
    sys.exit(main())
