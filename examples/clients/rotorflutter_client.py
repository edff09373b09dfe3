#!/usr/bin/env python3
"""A small client of the rotorflutter service, for an optimisation loop.

Standard library only. It submits an analysis document (the JSON that `rotorflutter run` takes)
to `POST /v1/analyses`, long-polls `GET /v1/analyses/{id}?wait=30` until the analysis is finished,
reads the flutter onsets from `GET /v1/analyses/{id}/onsets` and returns the flutter margin:

    margin [% of nominal rotor speed] = lowest onset rotor speed [% nominal] - 100

A positive margin means the blade is free of flutter up to that much over-speed. When the sweep
finds no onset, the margin is only known to be at least the top of the swept range minus 100:
`FlutterMargin.bounded` is then True and `margin_percent` is that lower bound.

Retries are safe: every submission carries an Idempotency-Key, so a retry after a time-out or a
dropped connection answers the analysis of the first attempt instead of queueing a second one;
a full queue (503) is retried after its Retry-After.

A `calibration` document (docs/MODEL.md §5.10) is run by `Client.calibrate`, which returns
the fitted design-variable values with how the fit ended, the variables held at a bound, the
combinations the targets cannot identify and the calibrated blade's `modes` document; with
damping targets each one's result, and with onset targets or targets under an aerodynamic
model the calibrated blade's `flutter_sweep` document (and each onset's result).

Command line:

    python3 rotorflutter_client.py --url http://127.0.0.1:8080 rotor-sweep.json

prints the margin (a number) on stdout and the onsets on stderr; given a calibration document it
prints the fitted values as a JSON object on stdout and the targets' residuals on stderr, and
exits with 3 when the fit did not converge.
"""

from __future__ import annotations

import argparse
import json
import os
import sys
import time
import urllib.error
import urllib.request
import uuid
from dataclasses import dataclass, field
from typing import Any, Optional

TERMINAL = ("succeeded", "failed", "cancelled")


class ServiceError(RuntimeError):
    """The service refused a request or an analysis did not succeed.

    `status` is the HTTP status (0 when no response came), `problem` the RFC 9457 problem
    document when the service sent one (its `errors` list names every offending field).
    """

    def __init__(self, message: str, status: int = 0, problem: Optional[dict] = None):
        super().__init__(message)
        self.status = status
        self.problem = problem or {}


@dataclass
class FlutterMargin:
    """The result of one flutter assessment."""

    margin_percent: float
    """Lowest onset rotor speed in per cent of nominal, minus 100 (a lower bound if `bounded`)."""
    bounded: bool
    """True when no onset was found: the margin is at least `margin_percent`."""
    analysis_id: str
    onsets: list = field(default_factory=list)
    """The onsets as the service reports them (aero_model, mode, coupled_with, percent_nominal…)."""
    gradient: dict = field(default_factory=dict)
    """d(margin_percent)/d(value) by design-variable name: the `d_percent_nominal` of the lowest
    onset, when the document names `design_variables` (docs/MODEL.md §5.8). Empty without
    them; zero for every variable when `bounded` (no onset in range: the margin does not move
    with the design until one enters the range)."""


@dataclass
class Calibration:
    """The result of one calibration."""

    values: dict
    """The fitted value by design-variable name."""
    converged: bool
    stop_reason: str
    analysis_id: str
    at_bound: dict = field(default_factory=dict)
    """"lower" or "upper" by the name of each variable that ended at a bound."""
    unidentifiable: list = field(default_factory=list)
    """Each combination the targets cannot identify, as {variable name: coefficient}."""
    targets: list = field(default_factory=list)
    """Each target's result (mode, rotor_speed_rad_s, target, start, fitted, residual,
    relative_residual, and under a model its aero_model and inter_blade_phase_index), as the
    service reports it."""
    calibrated_document: dict = field(default_factory=dict)
    """A `modes` document of the calibrated blade, ready to submit."""
    onset_targets: list = field(default_factory=list)
    """Each onset target's result (aero_model, inter_blade_phase_index, kind, coupling, target,
    start, fitted, residual, relative_residual in per cent of nominal, and the fitted onset's
    coupled_with, mode and frequency_hz), as the service reports it."""
    damping_targets: list = field(default_factory=list)
    """Each damping target's result (mode, rotor_speed_rad_s, aero_model,
    inter_blade_phase_index, target, start, fitted, residual, relative_residual; damping ratios
    as fractions of critical), as the service reports it."""
    calibrated_flutter_sweep: dict = field(default_factory=dict)
    """With onset targets or targets under a model: the calibrated blade's `flutter_sweep`
    document, ready to submit."""
    warnings: list = field(default_factory=list)


class Client:
    """A connection to one rotorflutter service."""

    def __init__(
        self,
        base_url: str = "http://127.0.0.1:8080",
        token: Optional[str] = None,
        request_timeout_s: float = 60.0,
        attempts: int = 5,
    ):
        self.base_url = base_url.rstrip("/")
        self.token = token
        # A long-poll answers after at most its `wait`; the socket time-out must be longer.
        self.request_timeout_s = request_timeout_s
        self.attempts = attempts

    def _request(
        self,
        method: str,
        path: str,
        body: Optional[bytes] = None,
        headers: Optional[dict] = None,
    ) -> tuple[int, dict, bytes]:
        """One HTTP exchange, retried on 503 and on connection failures; (status, headers, body)."""
        url = path if path.startswith("http") else self.base_url + path
        all_headers = {"Accept": "application/json"}
        if body is not None:
            all_headers["Content-Type"] = "application/json"
        if self.token:
            all_headers["Authorization"] = f"Bearer {self.token}"
        all_headers.update(headers or {})
        delay_s = 1.0
        for attempt in range(1, self.attempts + 1):
            request = urllib.request.Request(url, data=body, method=method, headers=all_headers)
            try:
                with urllib.request.urlopen(request, timeout=self.request_timeout_s) as response:
                    return response.status, dict(response.headers), response.read()
            except urllib.error.HTTPError as e:
                payload = e.read()
                if e.code == 503 and attempt < self.attempts:
                    retry_after = e.headers.get("Retry-After")
                    time.sleep(float(retry_after) if retry_after else delay_s)
                    delay_s *= 2
                    continue
                problem = _json_or_empty(payload)
                raise ServiceError(
                    f"{method} {path}: {e.code} {problem.get('detail') or e.reason}",
                    status=e.code,
                    problem=problem,
                ) from None
            except (urllib.error.URLError, TimeoutError, ConnectionError) as e:
                if attempt < self.attempts:
                    time.sleep(delay_s)
                    delay_s *= 2
                    continue
                raise ServiceError(f"{method} {path}: no answer from {url}: {e}") from None
        raise ServiceError(f"{method} {path}: gave up after {self.attempts} attempts")

    def _json(self, method: str, path: str, **kwargs: Any) -> Any:
        _, _, payload = self._request(method, path, **kwargs)
        return json.loads(payload)

    def submit(self, document: dict, idempotency_key: Optional[str] = None) -> dict:
        """Submits an analysis document; returns the analysis (id, status, links)."""
        key = idempotency_key or str(uuid.uuid4())
        return self._json(
            "POST",
            "/v1/analyses",
            body=json.dumps(document).encode(),
            headers={"Idempotency-Key": key},
        )

    def wait(self, analysis_id: str, timeout_s: float = 3600.0, poll_wait_s: float = 30.0) -> dict:
        """Long-polls until the analysis is succeeded, failed or cancelled; returns it."""
        deadline = time.monotonic() + timeout_s
        while True:
            analysis = self._json("GET", f"/v1/analyses/{analysis_id}?wait={poll_wait_s:g}")
            if analysis["status"] in TERMINAL:
                return analysis
            if time.monotonic() > deadline:
                raise ServiceError(
                    f"analysis {analysis_id} still {analysis['status']} after {timeout_s:g} s "
                    f"({analysis['progress']['points_done']}/{analysis['progress']['points_total']} points)"
                )

    def onsets(self, analysis_id: str) -> list:
        return self._json("GET", f"/v1/analyses/{analysis_id}/onsets")

    def results(self, analysis_id: str) -> dict:
        return self._json("GET", f"/v1/analyses/{analysis_id}/results")

    def flutter_margin(
        self,
        document: dict,
        aero_model: Optional[str] = None,
        timeout_s: float = 3600.0,
    ) -> FlutterMargin:
        """Runs a rotor `flutter_sweep` and returns its flutter margin.

        With `aero_model` (e.g. "wagner_inflow_periodic") only that model's onsets count;
        otherwise the lowest onset of every model in the document (the conservative choice).
        """
        if document.get("analysis") != "flutter_sweep":
            raise ValueError("the flutter margin needs a flutter_sweep document")
        analysis = self.submit(document)
        analysis_id = analysis["id"]
        analysis = self.wait(analysis_id, timeout_s=timeout_s)
        if analysis["status"] != "succeeded":
            raise ServiceError(
                f"analysis {analysis_id} {analysis['status']}: {analysis.get('error')}"
            )
        onsets = [
            o
            for o in self.onsets(analysis_id)
            if aero_model is None or o.get("aero_model") == aero_model
        ]
        rotor_onsets = [o for o in onsets if o.get("percent_nominal") is not None]
        if onsets and not rotor_onsets:
            raise ValueError("the onsets carry no percent_nominal: the margin needs a rotor sweep")
        names = [v["name"] for v in document.get("design_variables") or []]
        if rotor_onsets:
            lowest = min(rotor_onsets, key=lambda o: o["percent_nominal"])
            # the margin's gradient is that of the onset that sets it
            by_name = {
                s["design_variable"]: s.get("d_percent_nominal")
                for s in lowest.get("sensitivities") or []
            }
            missing = [n for n in names if by_name.get(n) is None]
            if missing:
                raise ServiceError(
                    f"analysis {analysis_id}: the lowest onset has no d_percent_nominal for {missing}"
                )
            gradient = {n: float(by_name[n]) for n in names}
            return FlutterMargin(lowest["percent_nominal"] - 100.0, False, analysis_id, onsets, gradient)
        # No onset in the range: the margin is at least the top of the swept range.
        results = self.results(analysis_id)
        swept = [
            p["percent_nominal"]
            for model in results.get("results", [])
            if aero_model is None or model.get("aero_model") == aero_model
            for p in model.get("points", [])
            if p.get("percent_nominal") is not None
        ]
        if not swept:
            raise ValueError("the sweep has no rotor-speed points: the margin needs a rotor sweep")
        return FlutterMargin(max(swept) - 100.0, True, analysis_id, [], {n: 0.0 for n in names})


    def calibrate(self, document: dict, timeout_s: float = 3600.0) -> Calibration:
        """Runs a `calibration` document and returns its fitted values.

        A fit that did not converge is a result (`converged` False, `stop_reason` says where
        it stopped), not an error; a failed analysis (a target's mode not found) raises.
        """
        if document.get("analysis") != "calibration":
            raise ValueError("calibrate needs a calibration document")
        analysis_id = self.submit(document)["id"]
        analysis = self.wait(analysis_id, timeout_s=timeout_s)
        if analysis["status"] != "succeeded":
            raise ServiceError(
                f"analysis {analysis_id} {analysis['status']}: {analysis.get('error')}"
            )
        out = self.results(analysis_id)
        return Calibration(
            values={v["name"]: float(v["value"]) for v in out["variables"]},
            converged=bool(out["converged"]),
            stop_reason=out["stop_reason"],
            analysis_id=analysis_id,
            at_bound={v["name"]: v["at_bound"] for v in out["variables"] if v.get("at_bound")},
            unidentifiable=[
                {c["design_variable"]: c["coefficient"] for c in combination["components"]}
                for combination in out["identifiability"]["unidentifiable"]
            ],
            targets=out["targets"],
            calibrated_document=out["calibrated_document"],
            onset_targets=out.get("onset_targets", []),
            damping_targets=out.get("damping_targets", []),
            calibrated_flutter_sweep=out.get("calibrated_flutter_sweep") or {},
            warnings=out.get("warnings", []),
        )


def _json_or_empty(payload: bytes) -> dict:
    try:
        value = json.loads(payload)
        return value if isinstance(value, dict) else {}
    except ValueError:
        return {}


def flutter_margin(document: dict, base_url: str = "http://127.0.0.1:8080", **kwargs: Any) -> float:
    """The flutter margin [% of nominal] of a rotor sweep, as a number (see `Client.flutter_margin`)."""
    return Client(base_url, token=os.environ.get("ROTORFLUTTER_TOKEN")).flutter_margin(
        document, **kwargs
    ).margin_percent


def main(argv: Optional[list] = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument(
        "document", help="a flutter_sweep or calibration analysis document (JSON file)"
    )
    parser.add_argument(
        "--url",
        default=os.environ.get("ROTORFLUTTER_URL", "http://127.0.0.1:8080"),
        help="the service (default $ROTORFLUTTER_URL or http://127.0.0.1:8080)",
    )
    parser.add_argument("--aero-model", help="count only this model's onsets")
    parser.add_argument("--timeout", type=float, default=3600.0, help="seconds to wait at most")
    args = parser.parse_args(argv)
    with open(args.document, encoding="utf-8") as f:
        document = json.load(f)
    client = Client(args.url, token=os.environ.get("ROTORFLUTTER_TOKEN"))
    if document.get("analysis") == "calibration":
        return _calibrate(client, document, args.timeout)
    try:
        result = client.flutter_margin(document, aero_model=args.aero_model, timeout_s=args.timeout)
    except ServiceError as e:
        return _report(e)
    except ValueError as e:
        print(f"error: {e}", file=sys.stderr)
        return 2
    for o in result.onsets:
        print(
            f"onset {o['aero_model']} {o['mode']} (coupled {o['coupled_with']}) at "
            f"{o['percent_nominal']:.1f} % nominal, {o['frequency_hz']:.2f} Hz",
            file=sys.stderr,
        )
    if result.bounded:
        print("no flutter onset in the swept range: the margin is a lower bound", file=sys.stderr)
    print(f"{result.margin_percent:.3f}")
    return 0


def _report(e: ServiceError) -> int:
    """Prints a refusal with every offending field; the exit status 1."""
    print(f"error: {e}", file=sys.stderr)
    for error in e.problem.get("errors", []):
        print(f"  {error.get('pointer') or '/'}: {error.get('message')}", file=sys.stderr)
    return 1


def _calibrate(client: Client, document: dict, timeout_s: float) -> int:
    try:
        result = client.calibrate(document, timeout_s=timeout_s)
    except ServiceError as e:
        return _report(e)
    for t in result.targets:
        under = (
            f" under {t['aero_model']}, n = {t['inter_blade_phase_index']}"
            if t.get("aero_model")
            else ""
        )
        print(
            f"{t['mode']} at {t['rotor_speed_rad_s']:.3f} rad/s{under}: target "
            f"{t['target']:.6g}, fitted {t['fitted']:.6g} ({t['relative_residual']:+.2e})",
            file=sys.stderr,
        )
    for t in result.damping_targets:
        print(
            f"damping of {t['mode']} at {t['rotor_speed_rad_s']:.3f} rad/s under "
            f"{t['aero_model']}, n = {t['inter_blade_phase_index']}: target {t['target']:.6g}, "
            f"fitted {t['fitted']:.6g} ({t['relative_residual']:+.2e})",
            file=sys.stderr,
        )
    for t in result.onset_targets:
        print(
            f"{t['aero_model']} {t['kind']} at n = {t['inter_blade_phase_index']}: target "
            f"{t['target']:.6g} %, fitted {t['fitted']:.6g} % ({t['relative_residual']:+.2e}), "
            f"coupled {t['coupled_with']}",
            file=sys.stderr,
        )
    for w in result.warnings:
        print(f"warning: {w}", file=sys.stderr)
    print(json.dumps(result.values))
    if not result.converged:
        print(f"not converged: {result.stop_reason}", file=sys.stderr)
        return 3
    return 0


if __name__ == "__main__":
    sys.exit(main())
