openapi: 3.1.0
info:
  title: rotorflutter
  version: 0.1.0
  summary: Rotor-blade flutter assessment with indicial aerodynamics, as a web service.
  description: |
    Submit analysis documents (the same JSON that `rotorflutter run` takes), poll or long-poll
    their status, and fetch results as JSON or CSV. Analyses run on a pool of at most two worker
    threads; the queue lives in SQLite, so a `202 Accepted` submission survives a crash.

    Every error is `application/problem+json` (RFC 9457) with a stable `type`
    (`urn:rotorflutter:problem:<slug>`), a `title`, the `status`, a human `detail` and, for
    validation failures, `errors`: every offending field by JSON pointer (RFC 6901).

    Units are SI and named in every field (`chord_m`, `rotor_speed_rad_s`); angles are degrees
    where the name says so (`pitch_step_deg`).

    Every response carries an `x-request-id` header (the client's own, or a generated UUID).

    Authentication is optional: when the server is started with a token (`--auth-token`,
    `ROTORFLUTTER_AUTH_TOKEN` or `ROTORFLUTTER_AUTH_TOKEN_FILE`), every operation but `/healthz`
    and `/readyz` requires `Authorization: Bearer <token>` and answers `401` (`unauthorized`,
    with `WWW-Authenticate: Bearer`) without it. Without a configured token nothing is required.

    Storage: a write refused because the database's file system is full (or has less than the
    configured free space, or the database is above its size quota with nothing finished left
    to evict) answers `507` (`storage-full`); one refused because the database cannot be written
    (read-only, failing, locked, or its file was deleted or replaced under the server) answers
    `503` (`storage-unavailable`); both carry `Retry-After`, and `/readyz` is not ready meanwhile.
    Each stored result carries a checksum verified on every read: a damaged one is a `500`
    (`damaged-result`) naming the analysis, never served. Finished analyses and their results
    are deleted after the configured retention (30 days by default); above the size quota the
    oldest finished analyses are evicted first. A body whose objects repeat a key is a `400`
    (`duplicate-key`); a validation answer lists the first 100 problems and counts them all.
  license:
    name: MIT OR Apache-2.0
    identifier: MIT OR Apache-2.0
servers:
  - url: http://127.0.0.1:8080
    description: the default of `rotorflutter serve`
security:
  - {}
  - bearerAuth: []
tags:
  - name: analyses
  - name: definitions
  - name: studies
  - name: operation

paths:
  /healthz:
    get:
      tags: [operation]
      operationId: healthz
      security: []
      summary: Liveness
      description: Answers while the process serves HTTP.
      responses:
        '200':
          description: The process is alive.
          content:
            application/json:
              schema:
                type: object
                required: [status]
                properties:
                  status: { const: ok }
  /readyz:
    get:
      tags: [operation]
      operationId: readyz
      security: []
      summary: Readiness
      description: |
        Ready when the database answers and can be written, its file is still the one the service
        opened, its file system keeps the configured free space, no write failed in the last few
        seconds, every worker thread runs and the service is not shutting down. Otherwise `503`
        (`unavailable`) whose detail says why, with `Retry-After`.
      responses:
        '200':
          description: Ready to take work.
          content:
            application/json:
              schema: { $ref: '#/components/schemas/Readiness' }
        '503': { $ref: '#/components/responses/Unavailable' }
  /openapi.yaml:
    get:
      tags: [operation]
      operationId: openapi
      summary: This document
      responses:
        '401': { $ref: '#/components/responses/Unauthorized' }
        '200':
          description: The OpenAPI description of the API (this file, as YAML).
          content:
            application/yaml:
              schema: { type: object, required: [openapi, info, paths] }

  /v1/blades:
    post:
      tags: [definitions]
      operationId: createBlade
      summary: Store a blade definition
      description: |
        Validated on the way in; analyses and rotors then reference it by id
        (`"blade": "<id>"`). An optional string `name` in the definition is shown in listings.
      requestBody:
        required: true
        content:
          application/json:
            schema: { $ref: '#/components/schemas/NamedBlade' }
            examples:
              uniform-hingeless:
                summary: A uniform hingeless beam by distributed properties (examples/uniform-rotating-beam.json)
                value:
                  name: "uniform-hingeless"
                  type: "distributed"
                  stations: [{"radius_m": 0.0, "chord_m": 0.05, "twist_deg": 0.0, "elastic_axis_chord_fraction": 0.25, "center_of_gravity_chord_fraction": 0.25, "mass_per_length_kg_m": 1.0, "flap_stiffness_n_m2": 1.0, "lag_stiffness_n_m2": 10.0, "torsion_stiffness_n_m2": 100.0, "torsional_inertia_kg_m": 1e-05}, {"radius_m": 1.0, "chord_m": 0.05, "twist_deg": 0.0, "elastic_axis_chord_fraction": 0.25, "center_of_gravity_chord_fraction": 0.25, "mass_per_length_kg_m": 1.0, "flap_stiffness_n_m2": 1.0, "lag_stiffness_n_m2": 10.0, "torsion_stiffness_n_m2": 100.0, "torsional_inertia_kg_m": 1e-05}]
                  root: {"type": "hingeless"}
                  element_count: 24
                  mode_count: 6
      responses:
        '401': { $ref: '#/components/responses/Unauthorized' }
        '201':
          description: Stored.
          headers:
            Location: { $ref: '#/components/headers/Location' }
          content:
            application/json:
              schema: { $ref: '#/components/schemas/StoredDefinition' }
        '400': { $ref: '#/components/responses/BadRequest' }
        '413': { $ref: '#/components/responses/PayloadTooLarge' }
        '415': { $ref: '#/components/responses/UnsupportedMediaType' }
        '422': { $ref: '#/components/responses/ValidationFailed' }
        '503': { $ref: '#/components/responses/StorageUnavailable' }
        '507': { $ref: '#/components/responses/StorageFull' }
    get:
      tags: [definitions]
      operationId: listBlades
      summary: List stored blades, newest first
      parameters:
        - $ref: '#/components/parameters/Limit'
        - $ref: '#/components/parameters/Before'
      responses:
        '401': { $ref: '#/components/responses/Unauthorized' }
        '200':
          description: One page.
          content:
            application/json:
              schema: { $ref: '#/components/schemas/DefinitionPage' }
        '400': { $ref: '#/components/responses/BadRequest' }
  /v1/blades/{id}:
    parameters:
      - $ref: '#/components/parameters/Id'
    get:
      tags: [definitions]
      operationId: getBlade
      summary: A stored blade
      responses:
        '401': { $ref: '#/components/responses/Unauthorized' }
        '200':
          description: The blade.
          content:
            application/json:
              schema: { $ref: '#/components/schemas/StoredDefinition' }
        '404': { $ref: '#/components/responses/NotFound' }

  /v1/rotors:
    post:
      tags: [definitions]
      operationId: createRotor
      summary: Store a rotor definition
      description: |
        A blade (inline or `"blade": "<id>"`) with blade count, radius, nominal rotor speed,
        collective, density and climb speed. Analyses reference it by id (`"rotor": "<id>"`).
      requestBody:
        required: true
        content:
          application/json:
            schema: { $ref: '#/components/schemas/RotorDefinition' }
            examples:
              four-bladed:
                summary: A four-bladed rotor with its blade inline (or the id of a stored blade)
                value:
                  name: "demo-rotor"
                  blade: {"type": "distributed", "stations": [{"radius_m": 0.0, "chord_m": 0.05, "twist_deg": 0.0, "elastic_axis_chord_fraction": 0.25, "center_of_gravity_chord_fraction": 0.25, "mass_per_length_kg_m": 1.0, "flap_stiffness_n_m2": 1.0, "lag_stiffness_n_m2": 10.0, "torsion_stiffness_n_m2": 100.0, "torsional_inertia_kg_m": 1e-05}, {"radius_m": 1.0, "chord_m": 0.05, "twist_deg": 0.0, "elastic_axis_chord_fraction": 0.25, "center_of_gravity_chord_fraction": 0.25, "mass_per_length_kg_m": 1.0, "flap_stiffness_n_m2": 1.0, "lag_stiffness_n_m2": 10.0, "torsion_stiffness_n_m2": 100.0, "torsional_inertia_kg_m": 1e-05}], "root": {"type": "hingeless"}, "element_count": 24, "mode_count": 6}
                  blade_count: 4
                  nominal_rotor_speed_rad_s: 40.0
                  collective_deg: 8.0
                  density_kg_m3: 1.225
                  climb_speed_m_s: 0.0
      responses:
        '401': { $ref: '#/components/responses/Unauthorized' }
        '201':
          description: Stored.
          headers:
            Location: { $ref: '#/components/headers/Location' }
          content:
            application/json:
              schema: { $ref: '#/components/schemas/StoredDefinition' }
        '400': { $ref: '#/components/responses/BadRequest' }
        '413': { $ref: '#/components/responses/PayloadTooLarge' }
        '415': { $ref: '#/components/responses/UnsupportedMediaType' }
        '422': { $ref: '#/components/responses/ValidationFailed' }
        '503': { $ref: '#/components/responses/StorageUnavailable' }
        '507': { $ref: '#/components/responses/StorageFull' }
    get:
      tags: [definitions]
      operationId: listRotors
      summary: List stored rotors, newest first
      parameters:
        - $ref: '#/components/parameters/Limit'
        - $ref: '#/components/parameters/Before'
      responses:
        '401': { $ref: '#/components/responses/Unauthorized' }
        '200':
          description: One page.
          content:
            application/json:
              schema: { $ref: '#/components/schemas/DefinitionPage' }
        '400': { $ref: '#/components/responses/BadRequest' }
  /v1/rotors/{id}:
    parameters:
      - $ref: '#/components/parameters/Id'
    get:
      tags: [definitions]
      operationId: getRotor
      summary: A stored rotor
      responses:
        '401': { $ref: '#/components/responses/Unauthorized' }
        '200':
          description: The rotor.
          content:
            application/json:
              schema: { $ref: '#/components/schemas/StoredDefinition' }
        '404': { $ref: '#/components/responses/NotFound' }

  /v1/analyses:
    post:
      tags: [analyses]
      operationId: submitAnalysis
      summary: Submit an analysis
      description: |
        The body is an analysis document, the same that `rotorflutter run` takes; a blade or rotor
        may be inline or referenced by the id of a stored definition. The document is validated
        before it is queued (every offending field is reported at once).

        `202` means the submission is committed to the database. A submission whose canonical
        input (keys sorted, references resolved) equals that of an analysis that already
        succeeded reuses the stored result: it is answered `succeeded` at once with
        `reused_result: true`. With an `Idempotency-Key`, a retry of the same request answers the
        analysis of the first (header `Idempotent-Replayed: true`); the same key with a different
        body is a `422`.
      parameters:
        - $ref: '#/components/parameters/IdempotencyKey'
      requestBody:
        required: true
        content:
          application/json:
            schema: { $ref: '#/components/schemas/AnalysisDocument' }
            examples:
              pitch-step-wing:
                summary: Pitch step of a wing section, Wagner aerodynamics (paper Figure 11)
                value:
                  analysis: pitch_step
                  section: { semichord_m: 0.05, elastic_axis_a_h: -0.5 }
                  airspeed_m_s: 62.83
                  aero_model: wagner
                  pitch_step_deg: 6.0
                  duration_s: 0.5
              pitch-step-rotor:
                summary: Pitch step of a four-bladed rotor's tip strip, Wagner++ (paper Table 3)
                value:
                  analysis: pitch_step
                  section: { semichord_m: 0.05, elastic_axis_a_h: -0.5 }
                  rotor_strip:
                    blade_count: 4
                    rotor_radius_m: 1.0
                    rotor_speed_rad_s: 62.83
                    radial_station_m: 1.0
                  density_kg_m3: 1.225
                  aero_model: wagner_inflow_periodic
                  pitch_step_deg: 6.0
              flutter-sweep-hp1:
                summary: Flutter sweep of the HP-1 typical section over airspeed (examples/typical-section-hp1.json)
                value:
                  analysis: "flutter_sweep"
                  blade: {"type": "typical_section", "semichord_m": 1.0, "elastic_axis_a_h": -0.2, "static_unbalance_x_alpha": 0.1, "radius_of_gyration_squared": 0.24, "mass_ratio": 20.0, "plunge_frequency_rad_s": 0.4, "pitch_frequency_rad_s": 1.0}
                  density_kg_m3: 1.225
                  sweep: {"unit": "m_s", "from": 0.5, "to": 3.0, "count": 51}
                  aero_models: ["quasi_steady", "wagner"]
              modes-fan-plot:
                summary: Fan plot of a uniform hingeless beam (examples/uniform-rotating-beam.json)
                value:
                  analysis: "modes"
                  blade: {"type": "distributed", "stations": [{"radius_m": 0.0, "chord_m": 0.05, "twist_deg": 0.0, "elastic_axis_chord_fraction": 0.25, "center_of_gravity_chord_fraction": 0.25, "mass_per_length_kg_m": 1.0, "flap_stiffness_n_m2": 1.0, "lag_stiffness_n_m2": 10.0, "torsion_stiffness_n_m2": 100.0, "torsional_inertia_kg_m": 1e-05}, {"radius_m": 1.0, "chord_m": 0.05, "twist_deg": 0.0, "elastic_axis_chord_fraction": 0.25, "center_of_gravity_chord_fraction": 0.25, "mass_per_length_kg_m": 1.0, "flap_stiffness_n_m2": 1.0, "lag_stiffness_n_m2": 10.0, "torsion_stiffness_n_m2": 100.0, "torsional_inertia_kg_m": 1e-05}], "root": {"type": "hingeless"}, "element_count": 24, "mode_count": 6}
                  rotor_speeds: {"unit": "rad_s", "from": 0.0, "to": 12.0, "count": 13}
              frequency-response:
                summary: Harmonic pitch oscillation against reduced frequency (paper Figure 5)
                value:
                  analysis: frequency_response
                  section: { semichord_m: 0.5, elastic_axis_a_h: -0.5 }
                  airspeed_m_s: 50.0
                  motion: pitch
                  aero_models: [quasi_steady, wagner]
                  frequencies: { axis: reduced_frequency, from: 0.01, to: 1.0, count: 100 }
      responses:
        '401': { $ref: '#/components/responses/Unauthorized' }
        '202':
          description: Accepted (committed); poll the `Location`.
          headers:
            Location: { $ref: '#/components/headers/Location' }
            Idempotent-Replayed:
              description: Present (`true`) when this answers a retry with a known Idempotency-Key.
              schema: { type: string, const: 'true' }
          content:
            application/json:
              schema: { $ref: '#/components/schemas/Analysis' }
        '400': { $ref: '#/components/responses/BadRequest' }
        '413': { $ref: '#/components/responses/PayloadTooLarge' }
        '415': { $ref: '#/components/responses/UnsupportedMediaType' }
        '422': { $ref: '#/components/responses/ValidationFailed' }
        '503': { $ref: '#/components/responses/QueueFull' }
        '507': { $ref: '#/components/responses/StorageFull' }
    get:
      tags: [analyses]
      operationId: listAnalyses
      summary: List analyses, newest first
      parameters:
        - $ref: '#/components/parameters/Limit'
        - $ref: '#/components/parameters/Before'
      responses:
        '401': { $ref: '#/components/responses/Unauthorized' }
        '200':
          description: One page.
          content:
            application/json:
              schema: { $ref: '#/components/schemas/AnalysisPage' }
        '400': { $ref: '#/components/responses/BadRequest' }
  /v1/analyses/{id}:
    parameters:
      - $ref: '#/components/parameters/Id'
    get:
      tags: [analyses]
      operationId: getAnalysis
      summary: Status, progress, timestamps and error of an analysis
      description: |
        With `wait`, a long-poll: answers as soon as the analysis reaches a terminal status
        (`succeeded`, `failed`, `cancelled`), or when `wait` seconds have passed, with its status
        then. `wait` is capped by the server's configured maximum (60 s by default).
      parameters:
        - name: wait
          in: query
          required: false
          description: Seconds to wait for a terminal status (a non-negative number).
          schema: { type: number, minimum: 0 }
      responses:
        '401': { $ref: '#/components/responses/Unauthorized' }
        '200':
          description: The analysis.
          content:
            application/json:
              schema: { $ref: '#/components/schemas/Analysis' }
        '400': { $ref: '#/components/responses/BadRequest' }
        '404': { $ref: '#/components/responses/NotFound' }
        '500': { $ref: '#/components/responses/DamagedResult' }
    delete:
      tags: [analyses]
      operationId: cancelAnalysis
      summary: Cancel an analysis
      description: |
        A queued analysis is cancelled at once (`200`, status `cancelled`). A running one stops at
        its next point (`202`, `cancel_requested: true`; poll until `cancelled`). Cancelling a
        cancelled analysis again answers `200`. A succeeded or failed analysis is deleted with its
        stored results (`204`; afterwards the analysis is `404`; a result that another analysis of
        the same input refers to stays for that analysis).
      responses:
        '401': { $ref: '#/components/responses/Unauthorized' }
        '200':
          description: Cancelled.
          content:
            application/json:
              schema: { $ref: '#/components/schemas/Analysis' }
        '202':
          description: Cancellation requested; the worker stops at its next point.
          content:
            application/json:
              schema: { $ref: '#/components/schemas/Analysis' }
        '204':
          description: The finished analysis and its stored results were deleted.
        '404': { $ref: '#/components/responses/NotFound' }
        '503': { $ref: '#/components/responses/StorageUnavailable' }
        '507': { $ref: '#/components/responses/StorageFull' }
  /v1/analyses/{id}/results:
    parameters:
      - $ref: '#/components/parameters/Id'
    get:
      tags: [analyses]
      operationId: getResults
      summary: 'The results, as JSON or (with Accept: text/csv) CSV'
      description: |
        Content negotiation by `Accept` (q-values honoured; JSON when absent). The CSV is the
        table of the output contract, header line first, stored at completion.
      responses:
        '401': { $ref: '#/components/responses/Unauthorized' }
        '200':
          description: The results.
          headers:
            Vary: { schema: { type: string, const: accept } }
          content:
            application/json:
              schema: { $ref: '#/components/schemas/AnalysisOutput' }
            text/csv:
              schema: { type: string }
        '404': { $ref: '#/components/responses/NotFound' }
        '406': { $ref: '#/components/responses/NotAcceptable' }
        '409': { $ref: '#/components/responses/Conflict' }
        '500': { $ref: '#/components/responses/DamagedResult' }
  /v1/analyses/{id}/results.csv:
    parameters:
      - $ref: '#/components/parameters/Id'
    get:
      tags: [analyses]
      operationId: getResultsCsv
      summary: The results as CSV
      responses:
        '401': { $ref: '#/components/responses/Unauthorized' }
        '200':
          description: The CSV table, header line first.
          content:
            text/csv:
              schema: { type: string }
        '404': { $ref: '#/components/responses/NotFound' }
        '409': { $ref: '#/components/responses/Conflict' }
        '500': { $ref: '#/components/responses/DamagedResult' }
  /v1/analyses/{id}/onsets:
    parameters:
      - $ref: '#/components/parameters/Id'
    get:
      tags: [analyses]
      operationId: getOnsets
      summary: The flutter onsets of a sweep
      description: |
        For the kinds that find flutter onsets (`flutter_sweep`; an empty list when no mode
        crosses the threshold). Other kinds answer `404` with a detail that says so.
      responses:
        '401': { $ref: '#/components/responses/Unauthorized' }
        '200':
          description: The onsets.
          content:
            application/json:
              schema: { $ref: '#/components/schemas/Onsets' }
        '404': { $ref: '#/components/responses/NotFound' }
        '409': { $ref: '#/components/responses/Conflict' }
        '500': { $ref: '#/components/responses/DamagedResult' }
  /v1/analyses/{id}/plot.svg:
    parameters:
      - $ref: '#/components/parameters/Id'
    get:
      tags: [analyses]
      operationId: getPlotSvg
      summary: The result as an SVG picture
      description: |
        A flutter sweep: frequency and damping ratio against the sweep parameter, one line per
        tracked mode, one panel pair per aerodynamic model, flutter onsets marked, the zero
        damping line and (rotors) the nominal speed and n/rev lines. A fan plot: the Campbell
        diagram. A section response: amplitude and phase, or the pitch-step history. Rendered
        once when the analysis succeeds.
      responses:
        '401': { $ref: '#/components/responses/Unauthorized' }
        '200':
          description: The picture.
          content:
            image/svg+xml:
              schema: { type: string }
        '404': { $ref: '#/components/responses/NotFound' }
        '409': { $ref: '#/components/responses/Conflict' }
        '500': { $ref: '#/components/responses/DamagedResult' }
  /v1/studies:
    post:
      tags: [studies]
      operationId: submitStudy
      summary: Submit a design study (a base document and its variants)
      description: |
        One request queues a set of variants of a base analysis document, each as an ordinary
        analysis: `variants`, a list of JSON Merge Patches (RFC 7396) applied to `base` one
        member each, or `grid`, axes over the base's `design_variables` (a `flutter_sweep`'s),
        whose cartesian product (last axis fastest) gives the members. An axis naming a design
        variable the base does not define gives its `property` (and `operation`, `span_range`).

        Every member is validated, cost-bounded and reused exactly as a `POST /v1/analyses`
        submission; at most 100 members, no more than the queue holds, and an estimated
        computing time of at most ten times the per-analysis limit. The study is committed whole
        or not at all (`503` when the queue cannot take its members now). A problem is named by
        JSON pointer into the study request: `/variants/3/sweep/count` for a patch that makes
        member 3 invalid; `/base/...`, with the grid member's values in the message, for a grid
        member. `Idempotency-Key` works as for analyses.
      parameters:
        - $ref: '#/components/parameters/IdempotencyKey'
      requestBody:
        required: true
        content:
          application/json:
            schema: { $ref: '#/components/schemas/StudyRequest' }
            examples:
              mass-ratio-patches:
                summary: The HP-1 typical section at three mass ratios (merge patches)
                value:
                  base:
                    analysis: "flutter_sweep"
                    blade: {"type": "typical_section", "semichord_m": 1.0, "elastic_axis_a_h": -0.2, "static_unbalance_x_alpha": 0.1, "radius_of_gyration_squared": 0.24, "mass_ratio": 20.0, "plunge_frequency_rad_s": 0.4, "pitch_frequency_rad_s": 1.0}
                    density_kg_m3: 1.225
                    sweep: {"unit": "m_s", "from": 0.5, "to": 3.0, "count": 11}
                    aero_models: ["wagner"]
                  variants:
                    - {"blade": {"mass_ratio": 10.0}}
                    - {}
                    - {"blade": {"mass_ratio": 40.0}}
      responses:
        '401': { $ref: '#/components/responses/Unauthorized' }
        '202':
          description: Accepted (every member committed); poll the `Location`.
          headers:
            Location: { $ref: '#/components/headers/Location' }
            Idempotent-Replayed:
              description: Present (`true`) when this answers a retry with a known Idempotency-Key.
              schema: { type: string, const: 'true' }
          content:
            application/json:
              schema: { $ref: '#/components/schemas/Study' }
        '400': { $ref: '#/components/responses/BadRequest' }
        '413': { $ref: '#/components/responses/PayloadTooLarge' }
        '415': { $ref: '#/components/responses/UnsupportedMediaType' }
        '422': { $ref: '#/components/responses/ValidationFailed' }
        '503': { $ref: '#/components/responses/QueueFull' }
        '507': { $ref: '#/components/responses/StorageFull' }
    get:
      tags: [studies]
      operationId: listStudies
      summary: List studies, newest first (without their member lists)
      parameters:
        - $ref: '#/components/parameters/Limit'
        - $ref: '#/components/parameters/Before'
      responses:
        '401': { $ref: '#/components/responses/Unauthorized' }
        '200':
          description: One page.
          content:
            application/json:
              schema: { $ref: '#/components/schemas/StudyPage' }
        '400': { $ref: '#/components/responses/BadRequest' }
  /v1/studies/{id}:
    parameters:
      - $ref: '#/components/parameters/Id'
    get:
      tags: [studies]
      operationId: getStudy
      summary: A study's status, counts per state and members
      responses:
        '401': { $ref: '#/components/responses/Unauthorized' }
        '200':
          description: The study; `done` when every member is finished.
          content:
            application/json:
              schema: { $ref: '#/components/schemas/Study' }
        '404': { $ref: '#/components/responses/NotFound' }
    delete:
      tags: [studies]
      operationId: cancelStudy
      summary: Cancel every unfinished member
      description: |
        Queued members are cancelled at once, running ones stop at their next point; finished
        members and their results stay. `202` when a running member was asked to stop.
      responses:
        '401': { $ref: '#/components/responses/Unauthorized' }
        '200':
          description: Every unfinished member is cancelled.
          content:
            application/json:
              schema: { $ref: '#/components/schemas/Study' }
        '202':
          description: Running members were asked to stop.
          content:
            application/json:
              schema: { $ref: '#/components/schemas/Study' }
        '404': { $ref: '#/components/responses/NotFound' }
  /v1/studies/{id}/results:
    parameters:
      - $ref: '#/components/parameters/Id'
    get:
      tags: [studies]
      operationId: getStudyResults
      summary: Every variant's onsets and sensitivities, as JSON rows
      description: |
        One row per variant and onset (one row with empty onset fields for a member without
        onsets, or not finished yet: `status` tells), keyed by `columns`: `variant_index`, the
        variant (`patch`, or `value[<name>]` per grid axis), `analysis_id`, `status`,
        `aero_model`, `blade_phase`, `kind`, `mode`, `parameter`, `onset_value`,
        `percent_nominal`, `frequency_hz`, then `d_value[<name>]` and
        `d_percent_nominal[<name>]` for every design variable with sensitivities.
      responses:
        '401': { $ref: '#/components/responses/Unauthorized' }
        '200':
          description: The table.
          content:
            application/json:
              schema: { $ref: '#/components/schemas/StudyResults' }
        '404': { $ref: '#/components/responses/NotFound' }
        '500': { $ref: '#/components/responses/DamagedResult' }
  /v1/studies/{id}/results.csv:
    parameters:
      - $ref: '#/components/parameters/Id'
    get:
      tags: [studies]
      operationId: getStudyResultsCsv
      summary: Every variant's onsets and sensitivities, as CSV
      responses:
        '401': { $ref: '#/components/responses/Unauthorized' }
        '200':
          description: The table of `/v1/studies/{id}/results`, header line first.
          content:
            text/csv:
              schema: { type: string }
        '404': { $ref: '#/components/responses/NotFound' }
        '500': { $ref: '#/components/responses/DamagedResult' }

components:
  parameters:
    Id:
      name: id
      in: path
      required: true
      description: A UUID as the service issued it.
      schema: { type: string, format: uuid }
    Limit:
      name: limit
      in: query
      required: false
      description: Items per page.
      schema: { type: integer, minimum: 1, maximum: 100, default: 20 }
    Before:
      name: before
      in: query
      required: false
      description: The id of the last item of the previous page (see `next`).
      schema: { type: string }
    IdempotencyKey:
      name: Idempotency-Key
      in: header
      required: false
      description: A client-chosen key (1-255 visible ASCII characters) that makes retries safe.
      schema: { type: string, pattern: '^[!-~]{1,255}$' }

  headers:
    Location:
      description: The path of the created resource.
      schema: { type: string }
    RetryAfter:
      description: Seconds to wait before retrying.
      schema: { type: integer, minimum: 0 }

  securitySchemes:
    bearerAuth:
      type: http
      scheme: bearer
      description: The token the server was started with; required only when one is configured.

  responses:
    Unauthorized:
      description: |
        A token is configured and the request did not carry it (`unauthorized`).
      headers:
        WWW-Authenticate:
          description: '`Bearer realm="rotorflutter"`'
          schema: { type: string }
      content:
        application/problem+json:
          schema: { $ref: '#/components/schemas/Problem' }
    BadRequest:
      description: |
        Malformed JSON (`malformed-json`, with line and column), an object with a key twice
        (`duplicate-key`, naming it by JSON pointer, with line and column) or bad parameters
        (`bad-request`).
      content:
        application/problem+json:
          schema: { $ref: '#/components/schemas/Problem' }
    NotFound:
      description: No resource with this id (`not-found`).
      content:
        application/problem+json:
          schema: { $ref: '#/components/schemas/Problem' }
    NotAcceptable:
      description: Neither JSON nor CSV is acceptable (`not-acceptable`).
      content:
        application/problem+json:
          schema: { $ref: '#/components/schemas/Problem' }
    Conflict:
      description: |
        The analysis is not in a state that allows this (`conflict`): no results before it has
        succeeded (a failed analysis's detail gives the reason).
      content:
        application/problem+json:
          schema: { $ref: '#/components/schemas/Problem' }
    PayloadTooLarge:
      description: The body exceeds the configured limit (`payload-too-large`; 1 MiB by default).
      content:
        application/problem+json:
          schema: { $ref: '#/components/schemas/Problem' }
    UnsupportedMediaType:
      description: The body was sent with a media type other than JSON (`unsupported-media-type`).
      content:
        application/problem+json:
          schema: { $ref: '#/components/schemas/Problem' }
    ValidationFailed:
      description: |
        The document is not acceptable (`validation`): `errors` lists the offending fields by
        JSON pointer (the first 100) and `error_count` counts them all. Also an Idempotency-Key
        reused with a different body (`idempotency-key-reused`).
      content:
        application/problem+json:
          schema: { $ref: '#/components/schemas/Problem' }
          example:
            type: urn:rotorflutter:problem:validation
            title: The document is not acceptable
            status: 422
            detail: '2 fields of the document are not acceptable: /section/semichord_m: must be greater than zero (got -0.05); /airspeed_m_s: must be a finite number'
            errors:
              - { pointer: /section/semichord_m, message: must be greater than zero (got -0.05) }
              - { pointer: /airspeed_m_s, message: must be a finite number }
            error_count: 2
    QueueFull:
      description: |
        The queue is full (`queue-full`), the service is shutting down (`unavailable`) or the
        database cannot be written now (`storage-unavailable`).
      headers:
        Retry-After: { $ref: '#/components/headers/RetryAfter' }
      content:
        application/problem+json:
          schema: { $ref: '#/components/schemas/Problem' }
    Unavailable:
      description: Not ready (`unavailable`); the detail says why.
      headers:
        Retry-After: { $ref: '#/components/headers/RetryAfter' }
      content:
        application/problem+json:
          schema: { $ref: '#/components/schemas/Problem' }
    StorageUnavailable:
      description: |
        The database cannot be written now (`storage-unavailable`): its file system is read-only
        or failing, it is locked for too long, or its file was deleted or replaced under the
        running server.
      headers:
        Retry-After: { $ref: '#/components/headers/RetryAfter' }
      content:
        application/problem+json:
          schema: { $ref: '#/components/schemas/Problem' }
    StorageFull:
      description: |
        No room for new work (`storage-full`): the database's file system is full or has less
        than the configured free space, or the database is above its size quota with nothing
        finished left to evict.
      headers:
        Retry-After: { $ref: '#/components/headers/RetryAfter' }
      content:
        application/problem+json:
          schema: { $ref: '#/components/schemas/Problem' }
    DamagedResult:
      description: |
        The stored result failed its checksum or cannot be read (`damaged-result`); the detail
        names the analysis. Submitting the analysis again computes it anew.
      content:
        application/problem+json:
          schema: { $ref: '#/components/schemas/Problem' }

  schemas:
    Problem:
      type: object
      description: RFC 9457 problem details.
      required: [type, title, status, detail]
      properties:
        type:
          type: string
          format: uri
          description: |
            `urn:rotorflutter:problem:` followed by one of malformed-json, bad-request, unauthorized,
            unsupported-media-type, not-acceptable, validation, not-found, method-not-allowed,
            conflict, idempotency-key-reused, payload-too-large, timeout, queue-full,
            unavailable, internal, storage-full, storage-unavailable, damaged-result,
            duplicate-key.
        title: { type: string }
        status: { type: integer }
        detail: { type: string }
        errors:
          type: array
          description: For `validation`, the offending fields (the first 100).
          maxItems: 100
          items: { $ref: '#/components/schemas/FieldError' }
        error_count:
          type: integer
          minimum: 1
          description: For `validation`, how many fields are offending in all.
    FieldError:
      type: object
      required: [pointer, message]
      properties:
        pointer:
          type: string
          description: JSON pointer (RFC 6901) into the submitted document; empty for the root.
          examples: [/section/semichord_m]
        message: { type: string }

    AnalysisStatus:
      type: string
      enum: [queued, running, succeeded, failed, cancelled]
    Analysis:
      type: object
      required: [id, kind, status, progress, created_at, started_at, finished_at, error, cancel_requested, reused_result, links]
      properties:
        id: { type: string, format: uuid }
        kind:
          type: string
          description: The document's `analysis` field.
          examples: [pitch_step]
        status: { $ref: '#/components/schemas/AnalysisStatus' }
        progress:
          type: object
          required: [points_done, points_total]
          properties:
            points_done: { type: integer, minimum: 0 }
            points_total: { type: integer, minimum: 0 }
        created_at: { type: string, format: date-time }
        started_at: { type: [string, 'null'], format: date-time }
        finished_at: { type: [string, 'null'], format: date-time }
        error:
          type: [string, 'null']
          description: Why a `failed` analysis failed (a numerical failure names its cause).
        cancel_requested: { type: boolean }
        reused_result:
          type: boolean
          description: The result is one stored for an identical earlier submission.
        links:
          type: object
          required: [self]
          properties:
            self: { type: string }
            results: { type: string }
            results_csv: { type: string }
            plot_svg: { type: string }
            onsets: { type: string }
    AnalysisPage:
      type: object
      required: [items, next]
      properties:
        items:
          type: array
          items: { $ref: '#/components/schemas/Analysis' }
        next:
          type: [string, 'null']
          description: The next page, when this one was full.

    AnalysisDocument:
      description: |
        An analysis document, tagged by `analysis`. The kinds' fields are defined by the numerical
        core (see `examples/` and the design note MODEL.md); the service validates them field by
        field and answers `422` with JSON pointers.
      oneOf:
        - $ref: '#/components/schemas/FlutterSweepDocument'
        - $ref: '#/components/schemas/ModesDocument'
        - $ref: '#/components/schemas/PitchStepDocument'
        - $ref: '#/components/schemas/FrequencyResponseDocument'
      discriminator:
        propertyName: analysis
        mapping:
          flutter_sweep: '#/components/schemas/FlutterSweepDocument'
          modes: '#/components/schemas/ModesDocument'
          pitch_step: '#/components/schemas/PitchStepDocument'
          frequency_response: '#/components/schemas/FrequencyResponseDocument'
    BladeOrId:
      description: A blade definition inline, or the id of a stored blade.
      oneOf:
        - type: string
          format: uuid
        - $ref: '#/components/schemas/BladeDefinition'
    RotorOrId:
      description: A rotor definition inline, or the id of a stored rotor.
      oneOf:
        - type: string
          format: uuid
        - $ref: '#/components/schemas/RotorDefinition'
    FlutterSweepDocument:
      type: object
      required: [analysis, sweep]
      description: |
        The eigen-sweep (flutter assessment): a rotor swept over rotor speed, or a blade or typical
        section in an airstream swept over airspeed. Results: frequency and damping of every
        tracked mode at every point; onsets where a mode's damping falls below the threshold.
      properties:
        analysis: { const: flutter_sweep }
        rotor: { $ref: '#/components/schemas/RotorOrId' }
        blade: { $ref: '#/components/schemas/BladeOrId' }
        density_kg_m3: { type: number, exclusiveMinimum: 0 }
        pitch_deg: { type: number }
        sweep:
          type: object
          required: [unit, from, to, count]
          properties:
            unit: { type: string, enum: [percent_nominal, rad_s, rpm, m_s] }
            from: { type: number }
            to: { type: number }
            count: { type: integer, minimum: 1 }
        aero_models:
          type: array
          items: { type: string, enum: [quasi_steady, wagner, wagner_inflow, wagner_inflow_periodic] }
        strip_count: { type: integer, minimum: 1, maximum: 200, description: 'Default 40.' }
        discretisation_check:
          type: boolean
          default: true
          description: |
            Solve each onset's bracket again with twice the strips and with 4 more modes and
            report both differences (`discretisation_check` of the onset). It about doubles a
            sweep's run time; false skips it.
        damping_threshold:
          type: number
          minimum: -0.5
          maximum: 0.5
          description: |
            A mode is unstable below this damping ratio (default 0). Under a negative threshold
            a mode whose damping crosses zero is reported too (its onset has damping_threshold 0).
        loads:
          type: object
          description: |
            Load switches l1, l2, l3, ma (the paper's Figure 9) and lag (lag aerodynamics: the
            lag velocity's lift and profile drag and the in-plane force; default true).
        periodicity:
          type: object
          properties:
            tolerance: { type: number }
            max_iterations: { type: integer }
            frequency:
              type: string
              enum: [mode, trim]
              default: mode
              description: |
                Where Wagner++ reads P_n = cos(2π(ν − n)/N_b): at each mode's own frequency,
                iterated (mode), or at the trim, ν = 0 (trim).
        solver:
          type: string
          enum: [fast, dense]
          default: fast
          description: |
            fast: one dense eigen-solve per point and model, Wagner++'s periodicity iteration by
            checked inverse iteration (counted dense fallback); dense: every iteration re-solves
            the whole eigenproblem. Both agree to 1e-6; each model's result reports
            eigen_solves, lu_factorisations and periodicity_fallbacks.
        blade_phases:
          type: array
          items: { type: integer, minimum: 0 }
          description: |
            Inter-blade phase indices n of a rotor sweep (default all, 0 … N_b−1). Every onset,
            result and point carries blade_phase {index, name}; first_onsets are the lowest
            over all indices.
    ModesDocument:
      type: object
      required: [analysis, blade, rotor_speeds]
      description: The structural fan plot (modes against rotor speed, without aerodynamics).
      properties:
        analysis: { const: modes }
        blade: { $ref: '#/components/schemas/BladeOrId' }
        rotor_speeds:
          type: object
          required: [unit, from, to, count]
          properties:
            unit: { type: string }
            from: { type: number }
            to: { type: number }
            count: { type: integer, minimum: 1 }
        mode_shapes: { type: boolean }
    Section:
      type: object
      required: [semichord_m, elastic_axis_a_h]
      properties:
        semichord_m: { type: number, exclusiveMinimum: 0 }
        elastic_axis_a_h:
          type: number
          description: Elastic axis aft of mid-chord in semichords (-0.5 is the quarter chord).
        airfoil: { type: object }
    RotorStrip:
      type: object
      required: [blade_count, rotor_radius_m, rotor_speed_rad_s]
      properties:
        blade_count: { type: integer, minimum: 1 }
        rotor_radius_m: { type: number, exclusiveMinimum: 0 }
        rotor_speed_rad_s: { type: number, exclusiveMinimum: 0 }
        radial_station_m: { type: number, exclusiveMinimum: 0 }
        climb_speed_m_s: { type: number }
    PitchStepDocument:
      type: object
      required: [analysis, section, pitch_step_deg]
      description: Pitch step of a wing section (`airspeed_m_s`) or rotor blade strip (`rotor_strip`).
      properties:
        analysis: { const: pitch_step }
        section: { $ref: '#/components/schemas/Section' }
        airspeed_m_s: { type: number }
        rotor_strip: { $ref: '#/components/schemas/RotorStrip' }
        density_kg_m3: { type: number }
        aero_model:
          type: string
          enum: [quasi_steady, wagner, wagner_inflow, wagner_inflow_periodic]
        initial_pitch_deg: { type: number }
        pitch_step_deg: { type: number }
        ramp_time_s: { type: number }
        duration_s: { type: number }
        output_samples: { type: integer }
    FrequencyResponseDocument:
      type: object
      required: [analysis, section, motion, frequencies]
      description: Harmonic pitch or plunge oscillation, exact from the linear state space.
      properties:
        analysis: { const: frequency_response }
        section: { $ref: '#/components/schemas/Section' }
        airspeed_m_s: { type: number }
        rotor_strip: { $ref: '#/components/schemas/RotorStrip' }
        trim: { type: object }
        motion: { type: string, enum: [pitch, plunge] }
        aero_models:
          type: array
          items: { type: string }
        frequencies:
          type: object
          required: [axis]
          description: Either explicit `values`, or a range of `count` points `from` ... `to`.
          oneOf:
            - required: [values]
              not: { anyOf: [{ required: [from] }, { required: [to] }, { required: [count] }] }
            - required: [from, to, count]
              not: { required: [values] }
          properties:
            axis: { type: string, enum: [reduced_frequency, per_rev, hz] }
            from: { type: number }
            to: { type: number }
            count: { type: integer, minimum: 1 }
            values:
              type: array
              minItems: 1
              items: { type: number }
    AnalysisOutput:
      type: object
      description: |
        The output of the document's kind, as `rotorflutter run` prints it. The section responses
        and the sweep name their kind in `analysis`; the fan plot (`modes`) answers its `points`.
      properties:
        analysis: { type: string }
    Onsets:
      type: array
      description: |
        The onsets of every kind of a sweep, in increasing parameter order (`first_onsets` holds
        each model's first, `offsets` the re-stabilisations, with the same fields).
      items:
        type: object
        properties:
          aero_model: { type: string }
          kind:
            type: string
            enum: [flutter, divergence, aerodynamic]
            description: |
              flutter: a structural root (tracked, or untracked with structural participation
              >= 0.05) oscillating; divergence: a real root with structural participation;
              aerodynamic: a root with (almost) no structural part.
          mode: { type: string, description: 'The unstable mode (e.g. F2, T1).' }
          coupled_with:
            type: string
            description: 'The pair doing most destabilising aerodynamic work (e.g. F2-T1), or one mode.'
          work_pairs:
            type: array
            description: |
              Aerodynamic work per cycle by pairs of modes, largest destabilising first (for a
              divergence root, the left-eigenvector sensitivity).
            items:
              type: object
              properties:
                modes: { type: array, items: { type: string }, minItems: 2, maxItems: 2 }
                work: { type: number }
                share: { type: number }
          participation_modal_amplitude:
            type: array
            items:
              type: object
              properties:
                mode: { type: string }
                share: { type: number }
          content:
            type: object
            properties:
              flap: { type: number }
              lag: { type: number }
              torsion: { type: number }
          tip_pitch_deg_per_tip_flap_percent_r: { type: [number, 'null'] }
          structural_participation: { type: number }
          eigenvalue_real: { type: number }
          from_sweep_start: { type: boolean }
          periodicity_converged: { type: [boolean, 'null'] }
          discretisation_check:
            type: [object, 'null']
            description: Null when the document's discretisation_check is false.
            properties:
              status: { type: string, enum: [checked, lost, skipped] }
              reason: { type: [string, 'null'] }
              strip_count: { type: integer }
              doubled_strip_count: { type: integer }
              doubled_strips_value: { type: [number, 'null'] }
              strip_difference: { type: [number, 'null'] }
              mode_count: { type: integer }
              more_modes_count: { type: integer }
              more_modes_value: { type: [number, 'null'] }
              mode_difference: { type: [number, 'null'] }
              unit: { type: string, enum: [percent_nominal, m_s] }
              warning_limit: { type: number }
              warning: { type: boolean }
          parameter: { type: string, enum: [rotor_speed, airspeed] }
          value: { type: number, description: The onset in the sweep's unit. }
          frequency_hz: { type: number }
          frequency_per_rev: { type: [number, 'null'] }
          rotor_speed_rpm: { type: [number, 'null'] }
          percent_nominal: { type: [number, 'null'] }
          damping_threshold: { type: number }
          participation:
            type: array
            items:
              type: object
              properties:
                mode: { type: string }
                share: { type: number }
          bracket_width: { type: number }
          bisections: { type: integer }

    BladeDefinition:
      type: object
      required: [type]
      description: |
        A blade, tagged by `type`: `distributed` (stations along the span with chord, twist,
        elastic axis and CG positions, mass, stiffnesses, torsional inertia; a hingeless or
        articulated root; a rotating finite-element beam gives the modes), `modal` (modes from
        the user's own FE program) or `typical_section` (the 2-DOF heave-pitch section). The
        fields of each are those of the examples in `examples/` (design note MODEL.md §4).
        Only a blade stored through `POST /v1/blades` may carry a `name` (see `NamedBlade`); an
        inline blade has none.
      properties:
        type: { type: string, enum: [distributed, modal, typical_section] }
    NamedBlade:
      description: A blade definition to store, with an optional name shown in listings.
      allOf:
        - $ref: '#/components/schemas/BladeDefinition'
        - type: object
          properties:
            name: { type: string }
    RotorDefinition:
      type: object
      required: [blade, blade_count]
      description: |
        A blade (inline or by id) with blade count, nominal rotor speed, collective, density and
        climb speed; the radius is the blade's tip radius.
        The nominal rotor speed is given once, in rad/s or in rpm (a `null` counts as absent).
      oneOf:
        - required: [nominal_rotor_speed_rad_s]
          properties:
            nominal_rotor_speed_rad_s: { type: number }
            nominal_rotor_speed_rpm: { type: 'null' }
        - required: [nominal_rotor_speed_rpm]
          properties:
            nominal_rotor_speed_rpm: { type: number }
            nominal_rotor_speed_rad_s: { type: 'null' }
      properties:
        name: { type: string }
        blade: { $ref: '#/components/schemas/BladeOrId' }
        blade_count: { type: integer, minimum: 1, maximum: 64 }
        nominal_rotor_speed_rad_s: { type: [number, 'null'], exclusiveMinimum: 0 }
        nominal_rotor_speed_rpm: { type: [number, 'null'], exclusiveMinimum: 0 }
        collective_deg: { type: number, minimum: -20, maximum: 30, default: 0 }
        density_kg_m3: { type: number, exclusiveMinimum: 0, default: 1.225 }
        climb_speed_m_s: { type: number, minimum: 0, default: 0 }
    StoredDefinition:
      type: object
      required: [id, name, created_at, definition, links]
      properties:
        id: { type: string, format: uuid }
        name: { type: [string, 'null'] }
        created_at: { type: string, format: date-time }
        definition: { type: object }
        links:
          type: object
          required: [self]
          properties:
            self: { type: string }
    DefinitionPage:
      type: object
      required: [items, next]
      properties:
        items:
          type: array
          items: { $ref: '#/components/schemas/StoredDefinition' }
        next: { type: [string, 'null'] }

    Readiness:
      type: object
      required: [status, workers, storage, queue]
      properties:
        status: { const: ready }
        workers: { type: integer, minimum: 1, maximum: 2 }
        storage:
          type: object
          required: [free_bytes, min_free_bytes, quota_bytes]
          properties:
            free_bytes:
              type: [integer, 'null']
              description: Free space on the database's file system (null when it cannot be read).
            min_free_bytes: { type: integer, description: Below this free space new work is refused. }
            quota_bytes: { type: integer, description: The size quota of the database's content. }
        queue:
          type: object
          required: [queued, running, capacity]
          properties:
            queued: { type: integer }
            running: { type: integer }
            capacity: { type: integer }

    StudyRequest:
      type: object
      required: [base]
      additionalProperties: false
      description: A base document and exactly one of `variants`, `grid`.
      properties:
        base:
          type: object
          description: |
            The analysis document every member starts from (an AnalysisDocument once its
            variant is applied: a patch may supply what the base leaves out).
        variants:
          type: array
          minItems: 1
          maxItems: 100
          description: JSON Merge Patches (RFC 7396), one member each.
          items: {}
        grid:
          type: array
          minItems: 1
          maxItems: 8
          description: Axes over design variables; at most 100 points in all.
          items: { $ref: '#/components/schemas/GridAxis' }
    GridAxis:
      type: object
      required: [name, values]
      additionalProperties: false
      properties:
        name:
          type: string
          pattern: '^[A-Za-z0-9_.-]{1,64}$'
          description: A design variable's name (the base's, or a new one with `property`).
        values:
          type: array
          minItems: 1
          items: { type: number }
        property:
          type: string
          description: Only for a variable the base does not define.
        operation:
          type: string
          enum: [scale, offset]
        span_range:
          type: array
          items: { type: number, minimum: 0, maximum: 1 }
          minItems: 2
          maxItems: 2
    StudyCounts:
      type: object
      required: [queued, running, succeeded, failed, cancelled, deleted]
      properties:
        queued: { type: integer, minimum: 0 }
        running: { type: integer, minimum: 0 }
        succeeded: { type: integer, minimum: 0 }
        failed: { type: integer, minimum: 0 }
        cancelled: { type: integer, minimum: 0 }
        deleted:
          type: integer
          minimum: 0
          description: Members whose analysis was deleted (by DELETE or retention).
    StudyMember:
      type: object
      required: [variant_index, variant, analysis_id, status, links]
      properties:
        variant_index: { type: integer, minimum: 0 }
        variant:
          description: The merge patch, or the grid values by design-variable name.
        analysis_id: { type: string, format: uuid }
        status:
          type: string
          enum: [queued, running, succeeded, failed, cancelled, deleted]
        links:
          type: object
          required: [analysis]
          properties:
            analysis: { type: string }
    Study:
      type: object
      required: [id, variant_form, axes, member_count, status, done, counts, created_at, links]
      properties:
        id: { type: string, format: uuid }
        variant_form: { type: string, enum: [patches, grid] }
        axes:
          type: array
          items: { type: string }
          description: The grid's design variables in axis order (empty for patches).
        member_count: { type: integer, minimum: 1, maximum: 100 }
        status:
          type: string
          enum: [queued, running, done]
        done:
          type: boolean
          description: Every member is finished (succeeded, failed, cancelled or deleted).
        counts: { $ref: '#/components/schemas/StudyCounts' }
        created_at: { type: string, format: date-time }
        members:
          type: array
          description: Every member in variant order (not in the list).
          items: { $ref: '#/components/schemas/StudyMember' }
        links:
          type: object
          required: [self, results, results_csv]
          properties:
            self: { type: string }
            results: { type: string }
            results_csv: { type: string }
    StudyPage:
      type: object
      required: [items, next]
      properties:
        items:
          type: array
          items: { $ref: '#/components/schemas/Study' }
        next:
          type: [string, 'null']
          description: The next page, when this one was full.
    StudyResults:
      type: object
      required: [id, done, columns, rows]
      properties:
        id: { type: string, format: uuid }
        done: { type: boolean }
        columns:
          type: array
          items: { type: string }
        rows:
          type: array
          items:
            type: object
            description: One value per column (null when empty).
