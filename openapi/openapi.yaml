# Generated from the code by `rotorflutter openapi` (src/service/openapi): do not edit.
# Regenerate: cargo run --bin rotorflutter -- openapi > openapi/openapi.yaml
components:
  headers:
    RetryAfter:
      description: Seconds to wait before retrying.
      schema:
        minimum: 0
        type: integer
    WwwAuthenticate:
      description: '`Bearer realm="rotorflutter"`'
      schema:
        type: string
  responses:
    BadRequest:
      content:
        application/problem+json:
          schema:
            $ref: '#/components/schemas/Problem'
      description: Malformed JSON (`malformed-json`, with line and column), an object with a key twice (`duplicate-key`, naming it by JSON pointer, with line and column), bad parameters (`bad-request`), or a query parameter the operation does not take (`bad-request`, naming it and those the operation takes).
    Conflict:
      content:
        application/problem+json:
          schema:
            $ref: '#/components/schemas/Problem'
      description: 'The analysis is not in a state that allows this (`conflict`): no results before it has succeeded (a failed analysis''s detail gives the reason).'
    DamagedResult:
      content:
        application/problem+json:
          schema:
            $ref: '#/components/schemas/Problem'
      description: The stored result failed its checksum or cannot be read (`damaged-result`); the detail names the analysis. Submitting the analysis again computes it anew.
    Internal:
      content:
        application/problem+json:
          schema:
            $ref: '#/components/schemas/Problem'
      description: An error of the service itself (`internal`); the detail and the log say what failed.
    NotAcceptable:
      content:
        application/problem+json:
          schema:
            $ref: '#/components/schemas/Problem'
      description: 'The request''s `Accept` admits none of the media types this operation answers, or its `Accept-Encoding` admits neither gzip nor identity (`not-acceptable`). Decided before the operation runs: nothing is stored, queued or cancelled.'
    NotFound:
      content:
        application/problem+json:
          schema:
            $ref: '#/components/schemas/Problem'
      description: No resource with this id (`not-found`).
    PayloadTooLarge:
      content:
        application/problem+json:
          schema:
            $ref: '#/components/schemas/Problem'
      description: The body exceeds the configured limit (`payload-too-large`; 1 MiB by default).
    QueueFull:
      content:
        application/problem+json:
          schema:
            $ref: '#/components/schemas/Problem'
      description: The queue is full (`queue-full`), the service is shutting down (`unavailable`) or the database cannot be written now (`storage-unavailable`).
      headers:
        Retry-After:
          $ref: '#/components/headers/RetryAfter'
    RequestTimeout:
      content:
        application/problem+json:
          schema:
            $ref: '#/components/schemas/Problem'
      description: 'The request''s body did not arrive within the request timeout (`timeout`; 30 s by default): a client that declared a length and sent less, or sent it too slowly.'
    ServerTimeout:
      content:
        application/problem+json:
          schema:
            $ref: '#/components/schemas/Problem'
      description: 'The service did not answer within its time limit (`server-timeout`): its storage or its work was slow; or every connection is busy with the service''s own work (`unavailable`). Retry after `Retry-After`.'
      headers:
        Retry-After:
          $ref: '#/components/headers/RetryAfter'
    StorageFull:
      content:
        application/problem+json:
          schema:
            $ref: '#/components/schemas/Problem'
      description: 'No room for new work (`storage-full`): the database''s file system is full or has less than the configured free space, or the database is above its size quota with nothing finished left to evict.'
      headers:
        Retry-After:
          $ref: '#/components/headers/RetryAfter'
    StorageUnavailable:
      content:
        application/problem+json:
          schema:
            $ref: '#/components/schemas/Problem'
      description: 'The database cannot be written now (`storage-unavailable`): its file system is read-only or failing, it is locked for too long, or its file was deleted or replaced under the running server.'
      headers:
        Retry-After:
          $ref: '#/components/headers/RetryAfter'
    Unauthorized:
      content:
        application/problem+json:
          schema:
            $ref: '#/components/schemas/Problem'
      description: A token is configured and the request did not carry it (`unauthorized`).
      headers:
        WWW-Authenticate:
          $ref: '#/components/headers/WwwAuthenticate'
    Unavailable:
      content:
        application/problem+json:
          schema:
            $ref: '#/components/schemas/Problem'
      description: Not ready (`unavailable`); the detail says why.
      headers:
        Retry-After:
          $ref: '#/components/headers/RetryAfter'
    UnsupportedMediaType:
      content:
        application/problem+json:
          schema:
            $ref: '#/components/schemas/Problem'
      description: 'The body was sent with a media type other than JSON, or with a content coding (`Content-Encoding`: bodies are read uncompressed) (`unsupported-media-type`).'
    ValidationFailed:
      content:
        application/problem+json:
          example:
            detail: '2 fields of the document are not acceptable: /section/semichord_m: must be greater than zero (got -0.05); /airspeed_m_s: must be a finite number'
            error_count: 2
            errors:
            - message: must be greater than zero (got -0.05)
              pointer: /section/semichord_m
            - message: must be a finite number
              pointer: /airspeed_m_s
            status: 422
            title: The document is not acceptable
            type: urn:rotorflutter:problem:validation
          schema:
            $ref: '#/components/schemas/Problem'
      description: 'The document is not acceptable (`validation`): `errors` lists the offending fields by JSON pointer (the first 100) and `error_count` counts them all. Also an Idempotency-Key reused with a different body (`idempotency-key-reused`).'
  schemas:
    AeroModel:
      description: Which unsteady contributions a strip carries (the paper's cases 1-3).
      enum:
      - quasi_steady
      - wagner
      - wagner_inflow
      - wagner_inflow_periodic
      - loewy
      type: string
    AerodynamicRoots:
      description: |-
        Where a sweep's points solve for their aerodynamic lag roots (the roots no structural mode
        is joined to).
      enum:
      - onsets
      - all
      type: string
    Airfoil:
      additionalProperties: false
      description: 'Steady airfoil data. The default is the thin airfoil: c_lα = 2π, α0 = 0, c_m0 = 0.'
      properties:
        lift_slope_per_rad:
          default: 6.283185307179586
          description: c_lα of the linear airfoil [1/rad]; ignored when a polar is given.
          format: double
          maximum: 100.0
          minimum: 1e-13
          type: number
        moment_coefficient_zero_lift:
          default: 0.0
          description: c_m0 about the quarter chord of the linear airfoil, positive nose-up.
          format: double
          type: number
        polar:
          default: null
          description: Tabulated polar, angles strictly increasing; outside its range the end slopes continue.
          items:
            $ref: '#/components/schemas/PolarPoint'
          minItems: 2
          type:
          - array
          - 'null'
        profile_drag_coefficient:
          default: 0.01
          description: |-
            Profile drag coefficient c_d0, taken constant (lag aerodynamics, crate::aero::strip).
            Default [`DEFAULT_PROFILE_DRAG`].
          format: double
          maximum: 0.2
          minimum: 0.0
          type: number
        zero_lift_angle_deg:
          default: 0.0
          description: Zero-lift angle of attack α0 of the linear airfoil [deg].
          format: double
          maximum: 30.0
          minimum: -30.0
          type: number
      type: object
    Analysis:
      description: 'An analysis: its status, progress, timestamps and error.'
      properties:
        cancel_requested:
          type: boolean
        created_at:
          format: date-time
          type: string
        error:
          description: Why a `failed` analysis failed (a numerical failure names its cause).
          type:
          - string
          - 'null'
        finished_at:
          format: date-time
          type:
          - string
          - 'null'
        id:
          format: uuid
          type: string
        kind:
          description: The document's `analysis` field.
          examples:
          - pitch_step
          type: string
        links:
          $ref: '#/components/schemas/AnalysisLinks'
        progress:
          $ref: '#/components/schemas/Progress'
        reused_result:
          description: The result is one stored for an identical earlier submission.
          type: boolean
        started_at:
          format: date-time
          type:
          - string
          - 'null'
        status:
          $ref: '#/components/schemas/AnalysisStatus'
      required:
      - id
      - kind
      - status
      - progress
      - created_at
      - cancel_requested
      - reused_result
      - links
      type: object
    AnalysisDocument:
      description: Every analysis kind, tagged by the document's `analysis` field.
      discriminator:
        mapping:
          calibration: '#/components/schemas/Calibration'
          flutter_sweep: '#/components/schemas/FlutterSweep'
          frequency_response: '#/components/schemas/FrequencyResponse'
          modes: '#/components/schemas/Modes'
          pitch_step: '#/components/schemas/PitchStep'
        propertyName: analysis
      oneOf:
      - $ref: '#/components/schemas/PitchStep'
      - $ref: '#/components/schemas/FrequencyResponse'
      - $ref: '#/components/schemas/Modes'
      - $ref: '#/components/schemas/FlutterSweep'
      - $ref: '#/components/schemas/Calibration'
    AnalysisLinks:
      description: |-
        Links of an analysis; the result links appear once it has succeeded (`onsets` only for
        kinds that have flutter onsets).
      properties:
        onsets:
          type:
          - string
          - 'null'
        plot_svg:
          type:
          - string
          - 'null'
        results:
          type:
          - string
          - 'null'
        results_csv:
          type:
          - string
          - 'null'
        self:
          type: string
      required:
      - self
      type: object
    AnalysisOutput:
      description: The result of any analysis kind.
      oneOf:
      - $ref: '#/components/schemas/PitchStepOutput'
      - $ref: '#/components/schemas/FrequencyResponseOutput'
      - $ref: '#/components/schemas/ModesOutput'
      - $ref: '#/components/schemas/FlutterSweepOutput'
      - $ref: '#/components/schemas/CalibrationOutput'
    AnalysisPage:
      properties:
        items:
          items:
            $ref: '#/components/schemas/Analysis'
          type: array
        next:
          description: 'The next page, when this one was full (by count, or by size: 256 KiB of items).'
          type:
          - string
          - 'null'
      required:
      - items
      type: object
    AnalysisStatus:
      description: Where an analysis is in its life.
      enum:
      - queued
      - running
      - succeeded
      - failed
      - cancelled
      type: string
    ArticulatedRoot:
      additionalProperties: false
      description: |-
        Articulated root: flap and lag hinges between the rotation axis and the blade root, then a
        pitch bearing restrained by the pitch link. The hinges are joined to the blade root (the
        first station) by rigid massless links.
      properties:
        flap_hinge_offset_m:
          description: Flap hinge distance from the rotation axis (0 ≤ e ≤ first station radius).
          format: double
          maximum: 1000.0
          minimum: 0
          type: number
        flap_hinge_spring_n_m_rad:
          description: 'Optional flap hinge spring (default 0: a free hinge).'
          format: double
          maximum: 100000000000.0
          minimum: 0
          type: number
        lag_damper_n_m_s_rad:
          description: Viscous lag damper, moment per lag rate about the lag hinge.
          format: double
          maximum: 10000000000.0
          minimum: 0
          type: number
        lag_hinge_offset_m:
          description: Lag hinge distance from the rotation axis (0 ≤ e ≤ first station radius).
          format: double
          maximum: 1000.0
          minimum: 0
          type: number
        lag_hinge_spring_n_m_rad:
          description: Optional lag hinge spring (default 0).
          format: double
          maximum: 100000000000.0
          minimum: 0
          type: number
        pitch_link_stiffness_n_m_rad:
          description: Torsional stiffness of the pitch link about the pitch bearing.
          format: double
          maximum: 100000000000.0
          minimum: 0.0001
          type: number
        type:
          const: articulated
          type: string
      required:
      - type
      - flap_hinge_offset_m
      - lag_hinge_offset_m
      - pitch_link_stiffness_n_m_rad
      type: object
    BladeDefinition:
      discriminator:
        mapping:
          distributed: '#/components/schemas/DistributedBlade'
          modal: '#/components/schemas/ModalBlade'
          typical_section: '#/components/schemas/TypicalSection'
        propertyName: type
      oneOf:
      - $ref: '#/components/schemas/DistributedBlade'
      - $ref: '#/components/schemas/ModalBlade'
      - $ref: '#/components/schemas/TypicalSection'
    BladeOrId:
      description: A blade definition inline, or the id of a stored blade.
      oneOf:
      - format: uuid
        type: string
      - $ref: '#/components/schemas/BladeDefinition'
    BladePhase:
      description: An inter-blade phase index and its name.
      properties:
        index:
          format: int32
          minimum: 0
          type: integer
        name:
          description: '`collective`, `cyclic`, `differential` or `n = k`.'
          type: string
      required:
      - index
      - name
      type: object
    BladeRoot:
      discriminator:
        mapping:
          articulated: '#/components/schemas/ArticulatedRoot'
          hingeless: '#/components/schemas/HingelessRoot'
        propertyName: type
      oneOf:
      - $ref: '#/components/schemas/ArticulatedRoot'
      - $ref: '#/components/schemas/HingelessRoot'
    BoundSide:
      description: Which bound a fitted value sits at.
      enum:
      - lower
      - upper
      type: string
    Calibration:
      additionalProperties: false
      description: The `calibration` document.
      properties:
        analysis:
          const: calibration
          type: string
        blade:
          $ref: '#/components/schemas/BladeOrId'
        collective_deg:
          description: Collective pitch of the test, degrees (turns the principal axes).
          format: double
          maximum: 45.0
          minimum: -45.0
          type: number
        damping_targets:
          description: Measured damping ratios under a model, read on `flutter_sweep`'s rotor.
          items:
            $ref: '#/components/schemas/DampingTarget'
          type: array
        design_variables:
          items:
            $ref: '#/components/schemas/CalibrationVariable'
          type: array
        flutter_sweep:
          oneOf:
          - $ref: '#/components/schemas/OnsetSweep'
            description: |-
              The flutter sweep the onset targets are found in, and the rotor the targets under a
              model are read on (required with either).
          - type: 'null'
        max_iterations:
          description: Trial steps of the fit, at most (1 to 200, default 50).
          maximum: 200
          minimum: 1
          type: integer
        nominal_rad_s:
          description: Nominal rotor speed of targets given in per cent of it.
          format: double
          maximum: 100000.0
          minimum: 1e-10
          type:
          - number
          - 'null'
        nominal_rpm:
          format: double
          maximum: 1000000.0
          minimum: 1e-9
          type:
          - number
          - 'null'
        onset_targets:
          description: Required onsets of `flutter_sweep` (docs/MODEL.md §5.10).
          items:
            $ref: '#/components/schemas/OnsetTarget'
          type: array
        targets:
          description: Measured frequencies, in vacuo or under a model (none when the other targets are all).
          items:
            $ref: '#/components/schemas/Target'
          type: array
      required:
      - analysis
      - blade
      - design_variables
      type: object
    CalibrationOutput:
      description: The `calibration` result.
      properties:
        analysis:
          const: calibration
          type: string
        calibrated_document:
          description: |-
            A `modes` document of the calibrated blade at the targets' rotor speeds: the variables
            written into its stations and root, ready for `rotorflutter run`.
          type: object
        calibrated_flutter_sweep:
          description: |-
            With onset targets or targets under a model: the `flutter_sweep` document of the
            calibrated blade on the section's rotor, ready for `rotorflutter run`.
          type:
          - object
          - 'null'
        calibrated_modes:
          $ref: '#/components/schemas/ModesOutput'
          description: 'That document''s result: the calibrated blade''s modes at the targets'' speeds.'
        converged:
          type: boolean
        cost:
          format: double
          type: number
        damping_targets:
          description: The damping targets' results (absent without damping targets).
          items:
            $ref: '#/components/schemas/DampingTargetResult'
          type: array
        identifiability:
          $ref: '#/components/schemas/Identifiability'
        iteration_count:
          description: Trial steps taken (accepted and rejected).
          minimum: 0
          type: integer
        iterations:
          items:
            $ref: '#/components/schemas/IterationRecord'
          type: array
        onset_targets:
          description: The onset targets' results (absent without onset targets).
          items:
            $ref: '#/components/schemas/OnsetTargetResult'
          type: array
        stop_reason:
          description: Why the fit stopped.
          type: string
        targets:
          items:
            $ref: '#/components/schemas/TargetResult'
          type: array
        variables:
          items:
            $ref: '#/components/schemas/FittedVariable'
          type: array
        warnings:
          items:
            type: string
          type: array
      required:
      - analysis
      - converged
      - stop_reason
      - iteration_count
      - cost
      - variables
      - targets
      - iterations
      - identifiability
      - calibrated_document
      - calibrated_modes
      - warnings
      type: object
    CalibrationVariable:
      additionalProperties: false
      description: A design variable with the bounds the fit keeps it within.
      properties:
        bounds:
          description: '[lower, upper], lower < upper, the start value inside.'
          items:
            format: double
            type: number
          type: array
        name:
          description: '`[A-Za-z0-9_.-]{1,64}`, unique.'
          pattern: ^[A-Za-z0-9_.-]{1,64}$
          type: string
        operation:
          $ref: '#/components/schemas/DesignOperation'
        property:
          $ref: '#/components/schemas/Property'
        span_range:
          items:
            format: double
            type: number
          type:
          - array
          - 'null'
        value:
          description: 'The start value (default 1 for a scale, 0 for an offset): the first-guess blade.'
          format: double
          type:
          - number
          - 'null'
      required:
      - name
      - property
      - operation
      - bounds
      type: object
    CheckStatus:
      description: Whether a discretisation check was done.
      enum:
      - checked
      - lost
      - skipped
      type: string
    CheckUnit:
      description: Unit of a discretisation check's differences.
      enum:
      - percent_nominal
      - m_s
      type: string
    Combination:
      description: A combination Σ cₖ·xₖ/(bound widthₖ) of the variables (unit vector c).
      properties:
        components:
          items:
            $ref: '#/components/schemas/CombinationComponent'
          type: array
        relative_singular_value:
          description: Its singular value over the largest.
          format: double
          type: number
      required:
      - relative_singular_value
      - components
      type: object
    CombinationComponent:
      properties:
        coefficient:
          format: double
          type: number
        design_variable:
          type: string
      required:
      - design_variable
      - coefficient
      type: object
    DampingTarget:
      additionalProperties: false
      description: A measured damping ratio of a named mode at a rotor speed under an aerodynamic model.
      properties:
        aero_model:
          $ref: '#/components/schemas/AeroModel'
          description: A model the `flutter_sweep` section runs.
        damping_ratio:
          description: |-
            ζ = −Re s/|s|, a fraction of critical (0.02 is 2 %) in (−1, 1), not zero: the
            residual is relative to it.
          format: double
          type: number
        inter_blade_phase_index:
          description: 0 … N_b − 1 (default 0, the collective).
          format: int32
          minimum: 0
          type: integer
        mode:
          description: The tracked mode's name at this point (F1, L1, T1, …).
          type: string
        rotor_speed:
          format: double
          maximum: 1000000.0
          minimum: 1e-9
          type: number
        rotor_speed_unit:
          $ref: '#/components/schemas/RotorSpeedUnit'
        weight:
          description: Weight of the relative residual (default 1).
          format: double
          maximum: 1000000.0
          minimum: 1e-9
          type: number
      required:
      - mode
      - rotor_speed
      - rotor_speed_unit
      - aero_model
      - damping_ratio
      type: object
    DampingTargetResult:
      description: 'A damping target''s result: damping ratios ζ = −Re s/|s| (fractions of critical).'
      properties:
        aero_model:
          $ref: '#/components/schemas/AeroModel'
        fitted:
          format: double
          type: number
        inter_blade_phase_index:
          format: int32
          minimum: 0
          type: integer
        mode:
          type: string
        relative_residual:
          description: (fitted − target)/|target|.
          format: double
          type: number
        residual:
          description: fitted − target.
          format: double
          type: number
        rotor_speed_rad_s:
          format: double
          type: number
        start:
          format: double
          type: number
        target:
          description: The measured ratio, the first-guess blade's and the fitted blade's.
          format: double
          type: number
        weight:
          format: double
          type: number
      required:
      - mode
      - rotor_speed_rad_s
      - aero_model
      - inter_blade_phase_index
      - weight
      - target
      - start
      - fitted
      - residual
      - relative_residual
      type: object
    DefinitionLinks:
      properties:
        self:
          type: string
      required:
      - self
      type: object
    DefinitionPage:
      description: 'One page: at most `limit` items and 256 KiB of them.'
      properties:
        items:
          items:
            $ref: '#/components/schemas/DefinitionSummary'
          type: array
        next:
          description: The next page, when this one was full (by count or by size).
          type:
          - string
          - 'null'
      required:
      - items
      type: object
    DefinitionSummary:
      description: 'What a list shows of a stored blade or rotor: never the definition (`links.self` reads it).'
      properties:
        created_at:
          format: date-time
          type: string
        id:
          format: uuid
          type: string
        links:
          $ref: '#/components/schemas/DefinitionLinks'
        name:
          description: At most 200 characters.
          type:
          - string
          - 'null'
        size_bytes:
          description: The size of the stored definition, in bytes.
          format: int64
          minimum: 0
          type: integer
      required:
      - id
      - size_bytes
      - created_at
      - links
      type: object
    DesignOperation:
      description: How `value` changes the property.
      enum:
      - scale
      - offset
      type: string
    DesignVariable:
      additionalProperties: false
      description: One design variable of the document.
      properties:
        name:
          description: 'The user''s identifier, `[A-Za-z0-9_.-]{1,64}`, unique: the key of the sensitivities.'
          pattern: ^[A-Za-z0-9_.-]{1,64}$
          type: string
        operation:
          $ref: '#/components/schemas/DesignOperation'
        property:
          $ref: '#/components/schemas/Property'
        span_range:
          description: |-
            [r_start, r_end] as fractions of the tip radius (default [0, 1]); distributed
            properties only.
          items:
            format: double
            type: number
          type:
          - array
          - 'null'
        value:
          description: The value the document is analysed at (default 1 for a scale, 0 for an offset).
          format: double
          type:
          - number
          - 'null'
      required:
      - name
      - property
      - operation
      type: object
    DiscretisationCheck:
      description: |-
        The onset solved again with twice the strips and with more modes (differences are
        variant minus nominal).
      properties:
        doubled_strip_count:
          minimum: 0
          type: integer
        doubled_strips_value:
          description: The onset with twice the strips, in the onset's `value` unit (rad/s or m/s).
          format: double
          type:
          - number
          - 'null'
        mode_count:
          minimum: 0
          type: integer
        mode_difference:
          format: double
          type:
          - number
          - 'null'
        more_modes_count:
          description: |-
            A typical section or a user's modal blade has all its modes: then this equals
            `mode_count`, `more_modes_value` the onset and the difference 0.
          minimum: 0
          type: integer
        more_modes_value:
          format: double
          type:
          - number
          - 'null'
        reason:
          description: Why the check is lost or skipped.
          type:
          - string
          - 'null'
        refinement:
          description: |-
            Where the check moved the onset by more than `warning_limit`: the finer
            discretisations solved, in order (strips doubled again, modes raised by 4 again, then
            both at their converged counts), each with the onset it gave; empty otherwise.
          items:
            $ref: '#/components/schemas/RefinementLevel'
          type: array
        status:
          $ref: '#/components/schemas/CheckStatus'
        strip_count:
          minimum: 0
          type: integer
        strip_difference:
          description: 'In `unit`: points of nominal speed for a rotor, m/s for an airstream.'
          format: double
          type:
          - number
          - 'null'
        unit:
          $ref: '#/components/schemas/CheckUnit'
        unrefined_value:
          description: |-
            Set when the refinement converged and its value replaced the onset's: the onset at
            the sweep's own discretisation, kept as a diagnostic.
          format: double
          type:
          - number
          - 'null'
        warning:
          description: |-
            The check or its refinement lost the event, or the refinement stopped at its finest
            discretisation with a difference still above `warning_limit`.
          type: boolean
        warning_limit:
          description: |-
            The difference above which the check warns, in `unit`: 0.5 points of nominal for a
            rotor; 0.5 % of the onset airspeed for an airstream.
          format: double
          type: number
      required:
      - status
      - strip_count
      - doubled_strip_count
      - mode_count
      - more_modes_count
      - unit
      - warning_limit
      - warning
      - refinement
      type: object
    DistributedBlade:
      additionalProperties: false
      description: A blade described by distributed properties.
      properties:
        element_count:
          maximum: 400
          minimum: 1
          type: integer
        mode_count:
          minimum: 1
          type: integer
        precone_deg:
          description: 'Precone: the blade axis is tilted up out of the rotor plane by this angle.'
          format: double
          maximum: 20.0
          minimum: -20.0
          type: number
        root:
          $ref: '#/components/schemas/BladeRoot'
        root_cutout_m:
          description: Inboard end of the aerodynamic surface; default the first station.
          format: double
          type:
          - number
          - 'null'
        stations:
          description: At least two, radius strictly increasing; the first is the blade root, the last the tip.
          items:
            $ref: '#/components/schemas/DistributedStation'
          minItems: 2
          type: array
        structural_damping_ratio:
          description: 'Viscous modal damping ratio added to every mode (ζ_s: 2·ζ_s·ω on the modal diagonal).'
          format: double
          maximum: 0.999
          minimum: 0.0
          type: number
        type:
          const: distributed
          type: string
      required:
      - type
      - stations
      - root
      type: object
    DistributedStation:
      additionalProperties: false
      description: One spanwise station of sectional properties.
      properties:
        airfoil:
          oneOf:
          - $ref: '#/components/schemas/Airfoil'
            description: Steady airfoil data; default the thin airfoil.
          - type: 'null'
        center_of_gravity_chord_fraction:
          description: Sectional centre of gravity from the leading edge.
          format: double
          maximum: 1.0
          minimum: 0.0
          type: number
        chord_m:
          format: double
          maximum: 1000.0
          minimum: 1e-12
          type: number
        droop_offset_m:
          description: Out-of-plane offset of the elastic axis, positive up (thrust direction).
          format: double
          type: number
        elastic_axis_chord_fraction:
          description: Elastic axis (shear centre, also taken as the tension centre) from the leading edge.
          format: double
          maximum: 1.0
          minimum: 0.0
          type: number
        flap_stiffness_n_m2:
          description: 'EI for out-of-plane (flapwise) bending: about the chordwise principal axis.'
          format: double
          maximum: 100000000000.0
          minimum: 0.0001
          type: number
        flapwise_inertia_kg_m:
          description: |-
            The part of `torsional_inertia_kg_m` that comes from mass spread through the thickness,
            Σ m ζ² (ζ normal to the chord). Default 0: the thin-section limit, in which the whole
            inertia is chordwise and the propeller moment stiffens torsion by Ω²·I.
          format: double
          maximum: 10000.0
          minimum: 0
          type: number
        lag_stiffness_n_m2:
          description: 'EI for in-plane (chordwise, lag) bending: about the principal axis normal to the chord.'
          format: double
          maximum: 100000000000.0
          minimum: 0.0001
          type: number
        mass_per_length_kg_m:
          format: double
          maximum: 10000.0
          minimum: 1e-11
          type: number
        radius_m:
          description: Distance from the rotation axis, measured along the undeformed (preconed) blade axis.
          format: double
          maximum: 1000.0
          minimum: 0
          type: number
        sweep_offset_m:
          description: |-
            In-plane offset of the elastic axis from the radial line, positive toward the leading
            edge (direction of rotation).
          format: double
          type: number
        torsion_stiffness_n_m2:
          description: GJ.
          format: double
          maximum: 100000000000.0
          minimum: 0.0001
          type: number
        torsional_inertia_kg_m:
          description: Polar mass moment of inertia per length about the elastic axis, Σ m (η² + ζ²).
          format: double
          maximum: 10000.0
          minimum: 1e-11
          type: number
        twist_deg:
          description: Built-in twist, positive nose-up.
          format: double
          maximum: 90.0
          minimum: -90.0
          type: number
      required:
      - radius_m
      - chord_m
      - elastic_axis_chord_fraction
      - center_of_gravity_chord_fraction
      - mass_per_length_kg_m
      - flap_stiffness_n_m2
      - lag_stiffness_n_m2
      - torsion_stiffness_n_m2
      - torsional_inertia_kg_m
      type: object
    ExactWakeOnset:
      description: A Wagner++ onset's counterpart under Loewy's model.
      properties:
        difference_percent_nominal:
          description: This onset minus Loewy's, in points of nominal rotor speed.
          format: double
          type:
          - number
          - 'null'
        frequency_hz:
          format: double
          type:
          - number
          - 'null'
        percent_nominal:
          format: double
          type:
          - number
          - 'null'
        value:
          description: |-
            Rotor speed [rad/s] of the Loewy onset of the same root at the same index: of the same
            kind, with at least [`SAME_ROOT_CONTENT`] of its modal energy in common
            (`OnsetRecord::content_overlap`), nearest to this one; null when Loewy's model has no
            such onset there.
          format: double
          type:
          - number
          - 'null'
      type: object
    FieldError:
      description: One offending field.
      properties:
        message:
          type: string
        pointer:
          description: JSON pointer into the submitted document, e.g. `/blade/stations/3/chord_m`.
          type: string
      required:
      - pointer
      - message
      type: object
    FittedVariable:
      properties:
        at_bound:
          oneOf:
          - $ref: '#/components/schemas/BoundSide'
            description: 'Set when the fitted value is at a bound: the bound, not the targets, decided it.'
          - type: 'null'
        lower:
          format: double
          type: number
        name:
          type: string
        operation:
          $ref: '#/components/schemas/DesignOperation'
        property:
          $ref: '#/components/schemas/Property'
        start_value:
          format: double
          type: number
        upper:
          format: double
          type: number
        value:
          format: double
          type: number
      required:
      - name
      - property
      - operation
      - start_value
      - value
      - lower
      - upper
      type: object
    FlutterEquationRecord:
      description: The flutter equation solved from a crossing of Loewy's model.
      properties:
        iterations:
          description: Newton iterations; null when not solved.
          minimum: 0
          type:
          - integer
          - 'null'
        reason:
          description: |-
            Why there is no neutral point (the onset is then the refined crossing of the mode's
            frequency iteration); null when solved.
          type:
          - string
          - 'null'
        residual:
          description: ‖T(iω_F; Ω_F)·q‖ / (‖T‖_F·‖q‖) at the neutral point; null when not solved.
          format: double
          type:
          - number
          - 'null'
        solved:
          description: Whether a neutral point was found in (or within half a grid step of) the bracket.
          type: boolean
      required:
      - solved
      type: object
    FlutterSweep:
      additionalProperties: false
      description: |-
        The `flutter_sweep` document: a `rotor` (rotor-speed sweep) or a `blade` in an airstream
        (a typical section or a clamped wing: airspeed sweep).
      oneOf:
      - properties:
          blade: false
          density_kg_m3: false
          pitch_deg: false
          sweep:
            properties:
              unit:
                enum:
                - percent_nominal
                - rad_s
                - rpm
        required:
        - rotor
      - properties:
          aero_models:
            items:
              enum:
              - quasi_steady
              - wagner
          blade_phases: false
          rotor: false
          sweep:
            properties:
              unit:
                const: m_s
        required:
        - blade
      properties:
        aero_models:
          description: |-
            Default: wagner, wagner_inflow and wagner_inflow_periodic for a rotor; wagner otherwise.
            On a rotor `loewy` (the exact returning wake) is added wherever
            wagner_inflow_periodic is swept, as its reference.
          items:
            $ref: '#/components/schemas/AeroModel'
          minItems: 1
          type:
          - array
          - 'null'
          uniqueItems: true
        aerodynamic_roots:
          $ref: '#/components/schemas/AerodynamicRoots'
          description: |-
            `"onsets"` (default): the aerodynamic lag roots are solved and listed at the sweep's
            first and last points, at both ends of every onset's grid bracket and wherever a point
            could not be certified; elsewhere the fast solver follows the structural roots by
            Newton on T(s) and proves, by an argument-principle count, that no other root is
            unstable, neutral or less damped than they (docs/MODEL.md §5.9). `"all"`: solved and
            listed at every point. Every point has `all_stable` and `least_damped_root` under both.
        analysis:
          const: flutter_sweep
          type: string
        blade:
          $ref: '#/components/schemas/BladeOrId'
        blade_phases:
          description: |-
            Inter-blade phase indices n a rotor sweep analyses (default all, 0 … N_b−1;
            crate::aeroelastic::sweep::phases). Not for an airstream.
          items:
            format: int32
            maximum: 63
            minimum: 0
            type: integer
          minItems: 1
          type:
          - array
          - 'null'
          uniqueItems: true
        damping_threshold:
          description: Flutter is where a mode's damping ratio falls below this (default 0).
          format: double
          maximum: 0.5
          minimum: -0.5
          type: number
        density_kg_m3:
          description: Air density of an airstream sweep [kg/m³] (a rotor has its own).
          format: double
          maximum: 10000.0
          minimum: 1e-11
          type:
          - number
          - 'null'
        design_variables:
          description: |-
            Scale factors and offsets of blade and rotor properties: the document is analysed at
            their values and the output gives every mode's and onset's derivatives with respect
            to them (crate::analysis::design_variables). Absent: no sensitivities, the output
            unchanged.
          items:
            $ref: '#/components/schemas/DesignVariable'
          type:
          - array
          - 'null'
        discretisation_check:
          description: |-
            Solve every onset's bracket again with twice the strips and with 4 more modes
            (default on).
          type: boolean
        loads:
          $ref: '#/components/schemas/LoadComponents'
        periodicity:
          $ref: '#/components/schemas/PeriodicitySettings'
        pitch_deg:
          description: Angle of attack of an airstream sweep at the blade's zero-twist reference [deg].
          format: double
          maximum: 20.0
          minimum: -20.0
          type:
          - number
          - 'null'
        rotor:
          $ref: '#/components/schemas/RotorOrId'
        solver:
          $ref: '#/components/schemas/Solver'
          description: |-
            `"fast"` (default): at most one dense eigen-solve per point and distinct system
            (Wagner++'s system at P = 1 is Wagner+'s on the collective and Wagner's off it, solved
            once; none at a point certified under `aerodynamic_roots: "onsets"`), Wagner++'s
            periodicity iteration by checked Newton on the reduced problem T(s; P);
            `"dense"`: every iteration re-solves the whole eigenproblem (the reference path). See
            [`Solver`].
        strip_count:
          description: |-
            Number of aerodynamic strips along the span; default [`DEFAULT_STRIP_COUNT`] (1 for a
            typical section).
          maximum: 200
          minimum: 1
          type:
          - integer
          - 'null'
        sweep:
          $ref: '#/components/schemas/SweepRange'
      required:
      - analysis
      - sweep
      type: object
    FlutterSweepOutput:
      description: The result of a `flutter_sweep` analysis.
      properties:
        aero_models:
          items:
            $ref: '#/components/schemas/AeroModel'
          type: array
        aerodynamic_roots:
          $ref: '#/components/schemas/AerodynamicRoots'
          description: Where the points list their aerodynamic roots (the document's `aerodynamic_roots`).
        analysis:
          const: flutter_sweep
          type: string
        blade_phases:
          description: The inter-blade phase indices analysed (empty off a rotor).
          items:
            $ref: '#/components/schemas/BladePhase'
          type: array
        design_variables:
          description: The document's design variables with their defaults filled in (absent without them).
          items:
            $ref: '#/components/schemas/DesignVariable'
          type:
          - array
          - 'null'
        first_onsets:
          description: |-
            Each model's first onset of any kind over every inter-blade phase index (the rotor's
            flutter boundary is the lowest over all indices), in the order of `aero_models`
            (models without an onset are left out).
          items:
            $ref: '#/components/schemas/OnsetRecord'
          type: array
        nominal_rotor_speed_rad_s:
          format: double
          type:
          - number
          - 'null'
        offsets:
          description: Where it rises above it again.
          items:
            $ref: '#/components/schemas/OnsetRecord'
          type: array
        onsets:
          description: |-
            Every onset of every kind, model and inter-blade phase index, in increasing parameter
            order: a mode's damping falls below the threshold, a real root crosses zero, an
            aerodynamic root goes unstable.
          items:
            $ref: '#/components/schemas/OnsetRecord'
          type: array
        parameter:
          type: string
        parameter_unit:
          type: string
        results:
          items:
            $ref: '#/components/schemas/ModelResult'
          type: array
        solver:
          $ref: '#/components/schemas/Solver'
          description: The solver the points were solved with.
        warnings:
          items:
            type: string
          type: array
      required:
      - analysis
      - parameter
      - parameter_unit
      - aero_models
      - blade_phases
      - onsets
      - first_onsets
      - offsets
      - results
      - warnings
      - solver
      - aerodynamic_roots
      type: object
    Frequencies:
      additionalProperties: false
      description: 'The frequencies of the sweep: `values`, or `count` evenly spaced points from `from` to `to`.'
      properties:
        axis:
          $ref: '#/components/schemas/FrequencyAxis'
        count:
          maximum: 10000
          minimum: 1
          type:
          - integer
          - 'null'
        from:
          format: double
          maximum: 1000000.0
          minimum: 1e-9
          type:
          - number
          - 'null'
        to:
          format: double
          maximum: 1000000.0
          minimum: 1e-9
          type:
          - number
          - 'null'
        values:
          items:
            format: double
            maximum: 1000000.0
            minimum: 1e-9
            type: number
          maxItems: 10000
          minItems: 1
          type:
          - array
          - 'null'
      required:
      - axis
      type: object
    FrequencyAxis:
      description: The frequency axis in which the sweep is given.
      enum:
      - reduced_frequency
      - per_rev
      - hz
      type: string
    FrequencyPoint:
      additionalProperties: false
      properties:
        frequency_rad_s:
          format: double
          maximum: 100000.0
          minimum: 0
          type: number
        rotor_speed_rad_s:
          format: double
          maximum: 100000.0
          minimum: 0
          type: number
      required:
      - rotor_speed_rad_s
      - frequency_rad_s
      type: object
    FrequencyResponse:
      additionalProperties: false
      description: The `frequency_response` document.
      properties:
        aero_models:
          description: 'Default: wagner, wagner_inflow and wagner_inflow_periodic on a rotor; wagner on a wing.'
          items:
            $ref: '#/components/schemas/AeroModel'
          minItems: 1
          type:
          - array
          - 'null'
        airspeed_m_s:
          format: double
          maximum: 10000.0
          minimum: 1e-11
          type:
          - number
          - 'null'
        analysis:
          const: frequency_response
          type: string
        density_kg_m3:
          format: double
          maximum: 10000.0
          minimum: 1e-11
          type: number
        frequencies:
          $ref: '#/components/schemas/Frequencies'
        loads:
          $ref: '#/components/schemas/LoadComponents'
        motion:
          $ref: '#/components/schemas/HarmonicMotion'
        rotor_strip:
          oneOf:
          - $ref: '#/components/schemas/RotorStrip'
          - type: 'null'
        section:
          $ref: '#/components/schemas/Section'
        trim:
          oneOf:
          - $ref: '#/components/schemas/StripTrim'
            description: Needed on a rotor strip.
          - type: 'null'
      required:
      - analysis
      - section
      - motion
      - frequencies
      type: object
    FrequencyResponseOutput:
      description: The result of a `frequency_response` analysis.
      properties:
        analysis:
          const: frequency_response
          type: string
        curves:
          items:
            $ref: '#/components/schemas/ResponseCurve'
          type: array
        frequency_hz:
          items:
            format: double
            type: number
          type: array
        frequency_per_rev:
          items:
            format: double
            type: number
          type:
          - array
          - 'null'
        inflow_ratio:
          format: double
          type:
          - number
          - 'null'
        motion:
          $ref: '#/components/schemas/HarmonicMotion'
        onset_speed_m_s:
          format: double
          type: number
        reduced_frequency:
          items:
            format: double
            type: number
          type: array
        thrust_coefficient:
          description: Strip trim (rotor only).
          format: double
          type:
          - number
          - 'null'
        wake_spacing_semichords:
          description: Loewy's wake spacing h in semichords (rotor only).
          format: double
          type:
          - number
          - 'null'
      required:
      - analysis
      - motion
      - onset_speed_m_s
      - reduced_frequency
      - frequency_hz
      - curves
      type: object
    FrequencyUnit:
      description: Unit of a target frequency.
      enum:
      - hz
      - rad_s
      - per_rev
      type: string
    GridAxis:
      additionalProperties: false
      description: 'One axis of a grid: a design variable and the values it takes.'
      properties:
        name:
          description: The design variable's `name` (the base's, or a new one with `property`).
          type: string
        operation:
          description: 'For a variable the base does not define: `scale` or `offset`.'
          type:
          - string
          - 'null'
        property:
          description: 'For a variable the base does not define: its `property`.'
          type:
          - string
          - 'null'
        span_range:
          description: 'For a variable the base does not define: `[r_start, r_end]`, fractions of the span.'
          items:
            format: double
            type: number
          type:
          - array
          - 'null'
        values:
          description: The values of its `value`, in order.
          items:
            format: double
            maximum: 1000000.0
            minimum: -1000000.0
            type: number
          type: array
      required:
      - name
      - values
      type: object
    HarmonicMotion:
      description: Which motion oscillates.
      enum:
      - pitch
      - plunge
      type: string
    Health:
      description: '`/healthz`: the process serves HTTP.'
      properties:
        status:
          pattern: ^ok$
          type: string
      required:
      - status
      type: object
    HingelessRoot:
      additionalProperties: false
      description: |-
        Hingeless root: the first station is clamped, unless a root spring is given for a rotation,
        which then becomes a spring-restrained degree of freedom.
      properties:
        flap_spring_n_m_rad:
          format: double
          maximum: 100000000000.0
          minimum: 0.0001
          type:
          - number
          - 'null'
        lag_spring_n_m_rad:
          format: double
          maximum: 100000000000.0
          minimum: 0.0001
          type:
          - number
          - 'null'
        torsion_spring_n_m_rad:
          description: Torsional root spring, e.g. a pitch link on a hingeless hub.
          format: double
          maximum: 100000000000.0
          minimum: 0.0001
          type:
          - number
          - 'null'
        type:
          const: hingeless
          type: string
      required:
      - type
      type: object
    Identifiability:
      properties:
        relative_threshold:
          description: Singular values below this fraction of the largest name an unidentifiable combination.
          format: double
          type: number
        singular_values:
          description: |-
            Singular values of the Jacobian of the weighted relative residuals with each column
            times its variable's bound width, decreasing, one per variable.
          items:
            format: double
            type: number
          type: array
        unidentifiable:
          description: The combinations whose singular value is below the threshold.
          items:
            $ref: '#/components/schemas/Combination'
          type: array
      required:
      - relative_threshold
      - singular_values
      - unidentifiable
      type: object
    InputMode:
      additionalProperties: false
      properties:
        damping_ratio:
          format: double
          maximum: 0.999
          minimum: 0.0
          type: number
        family:
          oneOf:
          - $ref: '#/components/schemas/ModeFamily'
          - type: 'null'
        flap_m:
          description: Shape at the stations, one value per station.
          items:
            format: double
            type: number
          type: array
        frequencies:
          description: Frequencies at several rotor speeds (rotor speed strictly increasing).
          items:
            $ref: '#/components/schemas/FrequencyPoint'
          minItems: 1
          type:
          - array
          - 'null'
        generalized_mass_kg:
          description: Generalized mass φᵀMφ of the shape as given.
          format: double
          maximum: 1000000.0
          minimum: 1e-9
          type: number
        lag_m:
          description: Optional (default zero).
          items:
            format: double
            type: number
          type: array
        name:
          description: At most 32 characters (crate::validation::MAX_MODE_NAME_CHARS), no control characters.
          maxLength: 32
          type:
          - string
          - 'null'
        nonrotating_frequency_rad_s:
          description: ω₀ at Ω = 0 (with `southwell_coefficient`), or give `frequencies`.
          format: double
          maximum: 100000.0
          minimum: 0
          type:
          - number
          - 'null'
        pitch_rad:
          items:
            format: double
            type: number
          type: array
        southwell_coefficient:
          description: K_s in ω² = ω₀² + K_s Ω² (default 0).
          format: double
          type:
          - number
          - 'null'
      required:
      - generalized_mass_kg
      - flap_m
      - pitch_rad
      type: object
    InstabilityKind:
      description: The kind of an instability.
      enum:
      - flutter
      - divergence
      - aerodynamic
      type: string
    IterationRecord:
      description: One trial step of the fit (iteration 0 is the start point).
      properties:
        accepted:
          type: boolean
        cost:
          description: |-
            ½ Σ (weighted relative residual)² at the trial point (null when it could not be
            evaluated).
          format: double
          type:
          - number
          - 'null'
        damping:
          description: The Levenberg-Marquardt damping μ after this trial.
          format: double
          type: number
        damping_ratios:
          description: |-
            With damping targets: each one's damping ratio at the trial point, in the order of
            `damping_targets` (null where the point could not be evaluated).
          items:
            format: double
            type:
            - number
            - 'null'
          type: array
        gain_ratio:
          format: double
          type:
          - number
          - 'null'
        iteration:
          minimum: 0
          type: integer
        onsets_percent_nominal:
          description: |-
            With onset targets: each one's onset at the trial point [% of nominal], in the order of
            `onset_targets` (null where the point could not be evaluated).
          items:
            format: double
            type:
            - number
            - 'null'
          type: array
        step_norm_scaled:
          description: ‖D·s‖ of the step (docs/MODEL.md §5.10).
          format: double
          type: number
        values:
          description: The trial point's values, in the order of `design_variables`.
          items:
            format: double
            type: number
          type: array
      required:
      - iteration
      - step_norm_scaled
      - damping
      - accepted
      - values
      type: object
    LeastDampedRoot:
      description: |-
        The root with the lowest damping ratio ζ = -Re s/|s| at a point (ties: the larger real
        part), among the tracked modes and the untracked roots. Tracked modes are structural; an
        untracked root is structural only when it is a real root with the structural
        participation of divergence, otherwise aerodynamic.
      properties:
        damping_ratio:
          format: double
          type: number
        eigenvalue_imag:
          format: double
          type: number
        eigenvalue_real:
          format: double
          type: number
        kind:
          $ref: '#/components/schemas/RootKind'
        mode:
          description: The tracked mode, for a structural root.
          type:
          - string
          - 'null'
      required:
      - eigenvalue_real
      - eigenvalue_imag
      - damping_ratio
      - kind
      type: object
    LoadComponents:
      additionalProperties: false
      description: Which load components the strip applies (the paper's Figure 9 switches 16-19).
      properties:
        l1:
          default: true
          description: L1, circulatory lift (Eq. 1).
          type: boolean
        l2:
          default: true
          description: L2, apparent-mass lift from ḧ and α̈ (Eq. 4).
          type: boolean
        l3:
          default: true
          description: L3, apparent-mass lift from α̇ (Eq. 5).
          type: boolean
        lag:
          default: true
          description: |-
            Lag aerodynamics (docs/MODEL.md §2.4a): the lift and profile-drag perturbations of the lag
            velocity and the in-plane force of every perturbation ([`LagAerodynamics`]).
          type: boolean
        ma:
          default: true
          description: Ma, apparent moment of inertia (Eq. 6).
          type: boolean
      type: object
    MemberLinks:
      properties:
        analysis:
          type: string
      required:
      - analysis
      type: object
    ModalBlade:
      additionalProperties: false
      description: Modes from the user's own finite-element program.
      properties:
        coriolis_matrix_per_rad_s:
          description: |-
            C with G_Coriolis = Ω·C in modal coordinates; n×n, skew-symmetric, each entry within
            ±1e5 (the physical range of a `_rad_s` quantity).
          items:
            items:
              format: double
              type: number
            type: array
          type:
          - array
          - 'null'
        modes:
          items:
            $ref: '#/components/schemas/InputMode'
          minItems: 1
          type: array
        root_cutout_m:
          format: double
          type:
          - number
          - 'null'
        stations:
          description: At least two, radius strictly increasing.
          items:
            $ref: '#/components/schemas/ModalStation'
          minItems: 2
          type: array
        type:
          const: modal
          type: string
      required:
      - type
      - stations
      - modes
      type: object
    ModalStation:
      additionalProperties: false
      description: Aerodynamic data of one station.
      properties:
        airfoil:
          oneOf:
          - $ref: '#/components/schemas/Airfoil'
          - type: 'null'
        chord_m:
          format: double
          maximum: 1000.0
          minimum: 1e-12
          type: number
        elastic_axis_chord_fraction:
          format: double
          maximum: 1.0
          minimum: 0.0
          type: number
        radius_m:
          format: double
          maximum: 1000.0
          minimum: 0
          type: number
        twist_deg:
          format: double
          maximum: 90.0
          minimum: -90.0
          type: number
      required:
      - radius_m
      - chord_m
      - elastic_axis_chord_fraction
      type: object
    ModeContent:
      description: The dominant content of a mode, as fractions of its modal kinetic energy (they sum to 1).
      properties:
        flap:
          format: double
          type: number
        lag:
          format: double
          type: number
        torsion:
          format: double
          type: number
      required:
      - flap
      - lag
      - torsion
      type: object
    ModeFamily:
      description: Family of a mode by its dominant content.
      enum:
      - flap
      - lag
      - torsion
      - other
      type: string
    ModeRecord:
      description: One structural mode at one sweep point.
      properties:
        damping_ratio:
          format: double
          type: number
        eigenvalue_imag:
          format: double
          type: number
        eigenvalue_real:
          format: double
          type: number
        frequency_hz:
          format: double
          type: number
        frequency_per_rev:
          format: double
          type:
          - number
          - 'null'
        low_confidence:
          description: 'The join is below the confidence threshold: inspect this mode here.'
          type: boolean
        name:
          type: string
        periodicity_converged:
          type:
          - boolean
          - 'null'
        periodicity_factor:
          description: 'Wagner++ only: the self-consistent periodicity factor and whether it converged.'
          format: double
          type:
          - number
          - 'null'
        periodicity_iterations:
          minimum: 0
          type:
          - integer
          - 'null'
        sensitivities:
          description: 'With `design_variables`: dζ and df per variable (crate::analysis::sweep_sensitivities).'
          items:
            $ref: '#/components/schemas/ModeSensitivity'
          type:
          - array
          - 'null'
        tracking_confidence:
          description: Confidence of the join to the previous point, in [0, 1] (1 at the first point).
          format: double
          type: number
      required:
      - name
      - frequency_hz
      - damping_ratio
      - eigenvalue_real
      - eigenvalue_imag
      - tracking_confidence
      - low_confidence
      type: object
    ModeResult:
      properties:
        content:
          $ref: '#/components/schemas/ModeContent'
        description:
          description: E.g. "F2 (78 % flap, 20 % torsion)".
          type: string
        family:
          $ref: '#/components/schemas/ModeFamily'
        frequency_hz:
          description: As `frequency_rad_s`, in Hz (negative for a statically divergent mode).
          format: double
          type: number
        frequency_per_rev:
          description: ω/Ω; absent at Ω = 0.
          format: double
          type:
          - number
          - 'null'
        frequency_rad_s:
          description: |-
            Signed: a mode whose stiffness is negative at this speed (ω² < 0, statically divergent,
            e.g. a negative Southwell coefficient beyond its speed) is reported as −√|ω²|.
          format: double
          type: number
        name:
          type: string
        shape:
          items:
            $ref: '#/components/schemas/ShapePoint'
          type:
          - array
          - 'null'
      required:
      - name
      - family
      - description
      - frequency_rad_s
      - frequency_hz
      - content
      type: object
    ModeSensitivity:
      description: |-
        A mode's derivatives at one point with respect to one variable (null where the
        derivative does not exist: a tied mode, a basis that is not continuous; a warning says
        why).
      properties:
        d_damping_ratio:
          description: dζ/d(value).
          format: double
          type:
          - number
          - 'null'
        d_frequency_hz:
          description: d(damped frequency [Hz])/d(value).
          format: double
          type:
          - number
          - 'null'
        design_variable:
          type: string
      required:
      - design_variable
      type: object
    ModelResult:
      description: All points of one aerodynamic model.
      properties:
        aero_model:
          $ref: '#/components/schemas/AeroModel'
        blade_phase:
          oneOf:
          - $ref: '#/components/schemas/BladePhase'
            description: |-
              The rotor's inter-blade phase index of these points (null off a rotor): a rotor has one
              result per model and index, in the order of `blade_phases`.
          - type: 'null'
        certificate_fallbacks:
          description: |-
            Points where the continuation or the certificate failed or could not tell, solved
            densely instead (their aerodynamic roots are listed).
          minimum: 0
          type: integer
        certified_points:
          description: |-
            Points solved without a dense eigen-solve, their other roots certified by an
            argument-principle count (`aerodynamic_roots: "onsets"` under the fast solver;
            docs/MODEL.md §5.9).
          minimum: 0
          type: integer
        eigen_solves:
          minimum: 0
          type: integer
        label:
          type: string
        lu_factorisations:
          description: |-
            The fast solver's complex LU factorisations and its modes re-done densely because a
            check failed (both 0 under `"dense"`).
          minimum: 0
          type: integer
        periodicity_fallbacks:
          minimum: 0
          type: integer
        points:
          description: |-
            Every sweep point; empty for a repeat under `aerodynamic_roots: "onsets"`, whose points
            are those of the result `same_system_as` names.
          items:
            $ref: '#/components/schemas/PointRecord'
          type: array
        same_system_as:
          oneOf:
          - $ref: '#/components/schemas/SystemSource'
            description: |-
              The model and index whose sweep this result repeats (the same system: e.g. Wagner at
              every index n ≠ 0, or Wagner+ off the collective, where it is Wagner's); null for a
              sweep solved for this result. Under `aerodynamic_roots: "onsets"` a repeat's points are
              written once, in its source: its `points` is empty (docs/SERVICE.md).
          - type: 'null'
        system_dimension:
          description: Size of the first-order system and the dense eigen-solves this model cost.
          minimum: 0
          type: integer
      required:
      - aero_model
      - label
      - system_dimension
      - eigen_solves
      - lu_factorisations
      - periodicity_fallbacks
      - certified_points
      - certificate_fallbacks
      - points
      type: object
    Modes:
      additionalProperties: false
      description: The `modes` document.
      properties:
        air_density_kg_m3:
          description: Air density, needed only by a typical section given by its mass ratio.
          format: double
          maximum: 10000.0
          minimum: 1e-11
          type:
          - number
          - 'null'
        analysis:
          const: modes
          type: string
        blade:
          $ref: '#/components/schemas/BladeOrId'
        collective_deg:
          description: Collective pitch added to the blade's twist, degrees (turns the principal axes).
          format: double
          maximum: 45.0
          minimum: -45.0
          type: number
        mode_shapes:
          description: Report every mode's shape at the model's stations.
          type: boolean
        rotor_speeds:
          $ref: '#/components/schemas/RotorSpeeds'
      required:
      - analysis
      - blade
      - rotor_speeds
      type: object
    ModesOutput:
      not:
        required:
        - analysis
      properties:
        nominal_rotor_speed_rad_s:
          format: double
          type:
          - number
          - 'null'
        points:
          items:
            $ref: '#/components/schemas/ModesPoint'
          type: array
      required:
      - points
      type: object
    ModesPoint:
      properties:
        modes:
          items:
            $ref: '#/components/schemas/ModeResult'
          type: array
        percent_nominal:
          format: double
          type:
          - number
          - 'null'
        rotor_speed_rad_s:
          format: double
          type: number
        rotor_speed_rpm:
          format: double
          type: number
      required:
      - rotor_speed_rad_s
      - rotor_speed_rpm
      - modes
      type: object
    NamedBlade:
      description: |-
        A blade definition to store (`POST /v1/blades`): one of the blade kinds of
        `BladeDefinition` with an optional `name` shown in listings.
      discriminator:
        propertyName: type
      oneOf:
      - additionalProperties: false
        description: A blade described by distributed properties.
        properties:
          element_count:
            maximum: 400
            minimum: 1
            type: integer
          mode_count:
            minimum: 1
            type: integer
          name:
            description: Shown in listings.
            type: string
          precone_deg:
            description: 'Precone: the blade axis is tilted up out of the rotor plane by this angle.'
            format: double
            maximum: 20.0
            minimum: -20.0
            type: number
          root:
            $ref: '#/components/schemas/BladeRoot'
          root_cutout_m:
            description: Inboard end of the aerodynamic surface; default the first station.
            format: double
            type:
            - number
            - 'null'
          stations:
            description: At least two, radius strictly increasing; the first is the blade root, the last the tip.
            items:
              $ref: '#/components/schemas/DistributedStation'
            minItems: 2
            type: array
          structural_damping_ratio:
            description: 'Viscous modal damping ratio added to every mode (ζ_s: 2·ζ_s·ω on the modal diagonal).'
            format: double
            maximum: 0.999
            minimum: 0.0
            type: number
          type:
            const: distributed
            type: string
        required:
        - type
        - stations
        - root
        type: object
      - additionalProperties: false
        description: Modes from the user's own finite-element program.
        properties:
          coriolis_matrix_per_rad_s:
            description: |-
              C with G_Coriolis = Ω·C in modal coordinates; n×n, skew-symmetric, each entry within
              ±1e5 (the physical range of a `_rad_s` quantity).
            items:
              items:
                format: double
                type: number
              type: array
            type:
            - array
            - 'null'
          modes:
            items:
              $ref: '#/components/schemas/InputMode'
            minItems: 1
            type: array
          name:
            description: Shown in listings.
            type: string
          root_cutout_m:
            format: double
            type:
            - number
            - 'null'
          stations:
            description: At least two, radius strictly increasing.
            items:
              $ref: '#/components/schemas/ModalStation'
            minItems: 2
            type: array
          type:
            const: modal
            type: string
        required:
        - type
        - stations
        - modes
        type: object
      - additionalProperties: false
        description: Two-degree-of-freedom heave-pitch section.
        properties:
          airfoil:
            oneOf:
            - $ref: '#/components/schemas/Airfoil'
            - type: 'null'
          elastic_axis_a_h:
            description: 'a_h: elastic axis aft of mid-chord in semichords.'
            format: double
            maximum: 1.0
            minimum: -1.0
            type: number
          mass_per_length_kg_m:
            format: double
            maximum: 10000.0
            minimum: 1e-11
            type:
            - number
            - 'null'
          mass_ratio:
            description: μ = m / (π ρ b²); give this or `mass_per_length_kg_m`.
            format: double
            maximum: 1000000.0
            minimum: 1e-9
            type:
            - number
            - 'null'
          name:
            description: Shown in listings.
            type: string
          pitch_frequency_rad_s:
            description: ω_α, uncoupled pitch frequency about the EA.
            format: double
            maximum: 100000.0
            minimum: 1e-10
            type: number
          plunge_frequency_rad_s:
            description: ω_h, uncoupled plunge frequency.
            format: double
            maximum: 100000.0
            minimum: 1e-10
            type: number
          radius_of_gyration_squared:
            description: 'r_α²: squared radius of gyration about the EA in semichords².'
            format: double
            maximum: 1000000.0
            minimum: 1e-9
            type: number
          semichord_m:
            format: double
            maximum: 1000.0
            minimum: 1e-12
            type: number
          static_unbalance_x_alpha:
            description: 'x_α: CG aft of the EA in semichords.'
            format: double
            type: number
          structural_damping_ratio:
            description: Viscous damping ratio of each uncoupled spring (default 0).
            format: double
            maximum: 0.999
            minimum: 0.0
            type: number
          type:
            const: typical_section
            type: string
        required:
        - type
        - semichord_m
        - elastic_axis_a_h
        - static_unbalance_x_alpha
        - radius_of_gyration_squared
        - plunge_frequency_rad_s
        - pitch_frequency_rad_s
        type: object
    OnsetKind:
      description: The kind of onset a target names.
      enum:
      - flutter
      - divergence
      type: string
    OnsetRecord:
      description: 'A refined onset (or offset: re-stabilisation) of any kind.'
      properties:
        aero_model:
          $ref: '#/components/schemas/AeroModel'
        bisections:
          minimum: 0
          type: integer
        blade_phase:
          oneOf:
          - $ref: '#/components/schemas/BladePhase'
            description: The rotor's inter-blade phase index that has this onset (null off a rotor).
          - type: 'null'
        bracket_width:
          description: Width of the final bisection bracket and the bisections taken.
          format: double
          type: number
        content:
          $ref: '#/components/schemas/ModeContent'
          description: Flap, lag and torsion shares of the eigenvector's kinetic energy (sum 1).
        coupled_with:
          type: string
        damping_jump:
          description: |-
            The mode's damping jumps across the threshold inside the final bracket instead of
            crossing it smoothly (its branch ends there: crate::aeroelastic::sweep::damping_jump);
            `value` is then where the jump was found, which depends on the refinement's path, and
            a warning says so.
          type: boolean
        damping_threshold:
          description: |-
            The damping ratio this onset crosses: the document's threshold, or 0 for a mode that
            grows (Re s beyond the neutral bound) under a negative threshold, which is reported
            whatever the threshold.
          format: double
          type: number
        discretisation_check:
          oneOf:
          - $ref: '#/components/schemas/DiscretisationCheck'
          - type: 'null'
        eigenvalue_real:
          format: double
          type: number
        exact_wake:
          oneOf:
          - $ref: '#/components/schemas/ExactWakeOnset'
            description: |-
              Wagner++ only: the same mode's onset at the same index under Loewy's exact returning
              wake, the error of the paper's approximation.
          - type: 'null'
        flutter_equation:
          oneOf:
          - $ref: '#/components/schemas/FlutterEquationRecord'
            description: |-
              Loewy's model at the neutral threshold: the flutter equation T(iω_F; Ω_F)·q = 0 solved
              from this crossing (docs/MODEL.md §3.6b); `value` and `frequency_hz` are then its
              solution. Absent for the other models.
          - type: 'null'
        frequency_hz:
          format: double
          type: number
        frequency_per_rev:
          format: double
          type:
          - number
          - 'null'
        from_sweep_start:
          description: 'The first sweep point is already unstable: the onset lies at or below it.'
          type: boolean
        kind:
          $ref: '#/components/schemas/InstabilityKind'
          description: '`flutter`, `divergence` or `aerodynamic` (crate::aeroelastic::classification).'
        mode:
          description: |-
            The mode that carries most of the onset eigenvector's modal energy (`participation`'s
            first): what the root is made of where it goes unstable (docs/MODEL.md §5.5).
          type: string
        parameter:
          description: '`rotor_speed` or `airspeed`.'
          type: string
        participation:
          description: By share of modal energy (kinetic plus strain).
          items:
            $ref: '#/components/schemas/Participation'
          type: array
        participation_modal_amplitude:
          description: By mass-normalised modal amplitude |q_i|·√M_ii.
          items:
            $ref: '#/components/schemas/Participation'
          type: array
        percent_nominal:
          format: double
          type:
          - number
          - 'null'
        periodicity_converged:
          type:
          - boolean
          - 'null'
        rotor_speed_rpm:
          format: double
          type:
          - number
          - 'null'
        sensitivities:
          description: |-
            With `design_variables`: d(value), d(percent_nominal) and d(frequency) per variable
            (crate::analysis::sweep_sensitivities).
          items:
            $ref: '#/components/schemas/OnsetSensitivity'
          type:
          - array
          - 'null'
        structural_participation:
          description: Structural participation of the crossing root.
          format: double
          type: number
        tied_blade_phases:
          description: |-
            In `first_onsets`: the other indices with the same onset (kind, mode, value and
            frequency equal to 1e-12 relative: the same system, e.g. n = 1 … N_b−1 under Wagner);
            empty elsewhere.
          items:
            $ref: '#/components/schemas/BladePhase'
          type: array
        tip_pitch_deg_per_tip_flap_percent_r:
          description: 'Rotor blades: tip pitch [deg] per tip flap displacement [% R]; null for sections.'
          format: double
          type:
          - number
          - 'null'
        tracked_mode:
          description: |-
            The tracked mode whose damping crossed, where it is not `mode`: a track keeps the name
            of the mode that dominates it at nominal speed (docs/MODEL.md §5.4), and may be made of
            another where it crosses. Null where the two agree, and for a root no track follows.
          type:
          - string
          - 'null'
        value:
          description: Rotor speed [rad/s] or airspeed [m/s].
          format: double
          type: number
        work_pairs:
          description: |-
            The aerodynamic work per cycle by pairs of modes, largest destabilising first; the
            first pair is `coupled_with`.
          items:
            $ref: '#/components/schemas/WorkPair'
          type: array
      required:
      - aero_model
      - kind
      - mode
      - coupled_with
      - parameter
      - value
      - frequency_hz
      - damping_threshold
      - participation
      - participation_modal_amplitude
      - work_pairs
      - content
      - structural_participation
      - eigenvalue_real
      - bracket_width
      - bisections
      - from_sweep_start
      - damping_jump
      type: object
    OnsetSensitivity:
      description: An onset's derivatives with respect to one variable.
      properties:
        d_frequency_hz:
          description: d(onset frequency [Hz])/d(value).
          format: double
          type:
          - number
          - 'null'
        d_percent_nominal:
          description: d(percent of nominal speed)/d(value); null off a rotor.
          format: double
          type:
          - number
          - 'null'
        d_value:
          description: d(onset value [rad/s or m/s])/d(value).
          format: double
          type:
          - number
          - 'null'
        design_variable:
          type: string
      required:
      - design_variable
      type: object
    OnsetSweep:
      additionalProperties: false
      description: |-
        The flutter sweep the onset targets are found in: the fields of a `flutter_sweep`
        document with the same meanings and defaults, its rotor's blade the calibration's.
      properties:
        aero_models:
          description: As a flutter sweep's (default the paper's three; Loewy's added with Wagner++).
          items:
            $ref: '#/components/schemas/AeroModel'
          type:
          - array
          - 'null'
        blade_phases:
          description: 'Default: the indices the onset targets name.'
          items:
            format: int32
            minimum: 0
            type: integer
          type:
          - array
          - 'null'
        damping_threshold:
          format: double
          type: number
        discretisation_check:
          description: |-
            As a flutter sweep's (default on: the onsets are the refined ones, the derivatives
            those of the sweep's own discretisation).
          type: boolean
        loads:
          $ref: '#/components/schemas/LoadComponents'
        periodicity:
          $ref: '#/components/schemas/PeriodicitySettings'
        rotor:
          $ref: '#/components/schemas/SweepRotor'
        strip_count:
          minimum: 0
          type:
          - integer
          - 'null'
        sweep:
          $ref: '#/components/schemas/SweepRange'
          description: A rotor-speed range (`percent_nominal`, `rad_s` or `rpm`).
      required:
      - rotor
      - sweep
      type: object
    OnsetTarget:
      additionalProperties: false
      description: |-
        A required onset: the rotor speed, in per cent of the sweep rotor's nominal speed, where
        the first onset of this model, index, kind (and coupling) is to lie.
      properties:
        aero_model:
          $ref: '#/components/schemas/AeroModel'
        coupling:
          description: |-
            The work table's coupling at the onset (`coupled_with`, e.g. "F2-T1" in either order,
            or one mode): only an onset with this coupling is the target's. Absent: any.
          type:
          - string
          - 'null'
        inter_blade_phase_index:
          format: int32
          minimum: 0
          type: integer
        kind:
          $ref: '#/components/schemas/OnsetKind'
        percent_nominal:
          format: double
          maximum: 1000000.0
          minimum: 1e-9
          type: number
        weight:
          description: Weight of the relative residual (default 1).
          format: double
          maximum: 1000000.0
          minimum: 1e-9
          type: number
      required:
      - aero_model
      - inter_blade_phase_index
      - kind
      - percent_nominal
      type: object
    OnsetTargetResult:
      description: An onset target's result, in per cent of the sweep rotor's nominal speed.
      properties:
        aero_model:
          $ref: '#/components/schemas/AeroModel'
        coupled_with:
          description: |-
            The fitted blade's onset: the work table's coupling there, the tracked mode and the
            onset frequency [Hz].
          type: string
        coupling:
          description: 'The coupling the target asks for (absent: any).'
          type:
          - string
          - 'null'
        fitted:
          format: double
          type: number
        frequency_hz:
          format: double
          type: number
        inter_blade_phase_index:
          format: int32
          minimum: 0
          type: integer
        kind:
          $ref: '#/components/schemas/OnsetKind'
        mode:
          type: string
        relative_residual:
          description: (fitted − target)/target.
          format: double
          type: number
        residual:
          description: fitted − target, points of nominal.
          format: double
          type: number
        start:
          format: double
          type: number
        target:
          description: The required onset, the first-guess blade's and the fitted blade's.
          format: double
          type: number
        weight:
          format: double
          type: number
      required:
      - aero_model
      - inter_blade_phase_index
      - kind
      - weight
      - target
      - start
      - fitted
      - residual
      - relative_residual
      - coupled_with
      - mode
      - frequency_hz
      type: object
    Onsets:
      description: The flutter onsets of a sweep (`onsets` of its output), in increasing parameter order.
      items:
        $ref: '#/components/schemas/OnsetRecord'
      type: array
    OpenApiDocument:
      description: '`/openapi.yaml`: this document (as YAML).'
      properties:
        info:
          type: object
        openapi:
          type: string
        paths:
          type: object
      required:
      - openapi
      - info
      - paths
      type: object
    Participation:
      description: A mode's share in the unstable eigenvector.
      properties:
        mode:
          type: string
        share:
          format: double
          type: number
      required:
      - mode
      - share
      type: object
    PeriodicityFrequency:
      description: The two readings of the paper's periodicity factor (docs/MODEL.md §3.6a).
      enum:
      - mode
      - trim
      type: string
    PeriodicitySettings:
      additionalProperties: false
      description: Wagner++ periodicity-factor iteration (MODEL.md §3).
      properties:
        frequency:
          $ref: '#/components/schemas/PeriodicityFrequency'
          default: mode
          description: |-
            `mode` (default): P_n at each mode's own damped frequency, iterated; `trim`: P_n at
            ω = 0, cos(2πn/N_b), one factor for every mode (docs/MODEL.md §3.6a).
        max_iterations:
          default: 25
          maximum: 200
          minimum: 1
          type: integer
        tolerance:
          default: 1e-6
          description: Relative change of the mode's frequency that ends the iteration.
          format: double
          maximum: 0.01
          minimum: 1e-12
          type: number
      type: object
    Phasor:
      description: Amplitude and phase of one normalised complex load.
      properties:
        amplitude:
          format: double
          type: number
        imag:
          format: double
          type: number
        phase_deg:
          format: double
          type: number
        real:
          format: double
          type: number
      required:
      - amplitude
      - phase_deg
      - real
      - imag
      type: object
    PitchStep:
      additionalProperties: false
      description: The `pitch_step` document.
      properties:
        aero_model:
          oneOf:
          - $ref: '#/components/schemas/AeroModel'
            description: 'Default: `wagner_inflow` on a rotor, `wagner` on a wing.'
          - type: 'null'
        airspeed_m_s:
          description: Onset speed of a wing section [m/s] (give this or `rotor_strip`).
          format: double
          maximum: 10000.0
          minimum: 1e-11
          type:
          - number
          - 'null'
        analysis:
          const: pitch_step
          type: string
        density_kg_m3:
          format: double
          maximum: 10000.0
          minimum: 1e-11
          type: number
        duration_s:
          description: 'Simulated time; default: long enough for both the Wagner and the inflow transient [s].'
          format: double
          maximum: 600.0
          minimum: 1e-9
          type:
          - number
          - 'null'
        initial_pitch_deg:
          description: 'Pitch before the step [deg]; default: the airfoil''s zero-lift angle (a step from zero lift).'
          format: double
          maximum: 30.0
          minimum: -30.0
          type:
          - number
          - 'null'
        loads:
          $ref: '#/components/schemas/LoadComponents'
        output_samples:
          description: Number of evenly spaced samples in the time histories.
          maximum: 100000
          minimum: 2
          type: integer
        pitch_step_deg:
          description: Size of the step Δθ [deg].
          format: double
          maximum: 30.0
          minimum: -30.0
          not:
            const: 0
          type: number
        ramp_time_s:
          description: Duration of a smooth (cosine) ramp; 0 is an ideal step [s].
          format: double
          maximum: 1000000.0
          minimum: 0
          type: number
        rotor_strip:
          oneOf:
          - $ref: '#/components/schemas/RotorStrip'
            description: The strip's rotor (give this or `airspeed_m_s`).
          - type: 'null'
        section:
          $ref: '#/components/schemas/Section'
      required:
      - analysis
      - section
      - pitch_step_deg
      type: object
    PitchStepHistory:
      description: Time histories, one array per quantity.
      properties:
        circulatory_lift_n_m:
          items:
            format: double
            type: number
          type: array
        effective_angle_of_attack_deg:
          items:
            format: double
            type: number
          type: array
        inflow_ratio:
          items:
            format: double
            type: number
          type: array
        moment_n:
          items:
            format: double
            type: number
          type: array
        pitch_deg:
          items:
            format: double
            type: number
          type: array
        thrust_coefficient:
          items:
            format: double
            type: number
          type: array
        time_s:
          items:
            format: double
            type: number
          type: array
        total_lift_n_m:
          items:
            format: double
            type: number
          type: array
      required:
      - time_s
      - pitch_deg
      - effective_angle_of_attack_deg
      - circulatory_lift_n_m
      - total_lift_n_m
      - moment_n
      - inflow_ratio
      - thrust_coefficient
      type: object
    PitchStepOutput:
      description: The result of a `pitch_step` analysis.
      properties:
        aero_model:
          $ref: '#/components/schemas/AeroModel'
        analysis:
          const: pitch_step
          type: string
        duration_s:
          format: double
          type: number
        history:
          $ref: '#/components/schemas/PitchStepHistory'
        onset_speed_m_s:
          format: double
          type: number
        steady:
          $ref: '#/components/schemas/PitchStepSteady'
        time_step_s:
          format: double
          type: number
      required:
      - analysis
      - aero_model
      - onset_speed_m_s
      - time_step_s
      - duration_s
      - steady
      - history
      type: object
    PitchStepSteady:
      description: Steady results.
      properties:
        effective_angle_of_attack_deg:
          format: double
          type: number
        history_settled:
          description: Whether the end of the time history lies within 0.1 % of the steady state.
          type: boolean
        incremental_lift_deficiency:
          description: dα_eff/dθ about the final steady state (linearised inflow); null on a wing.
          format: double
          type:
          - number
          - 'null'
        inflow_ratio:
          format: double
          type:
          - number
          - 'null'
        lift_deficiency:
          description: Secant ratio Δα_eff/Δθ between the steady states before and after the step.
          format: double
          type: number
        miller_lift_deficiency:
          description: Miller's C = 1/(1 + N_b·b/(R·√(2C_T,0))) at `thrust_coefficient_mean` (hover only).
          format: double
          type:
          - number
          - 'null'
        pitch_deg:
          format: double
          type: number
        thrust_coefficient_mean:
          description: Local (annulus) thrust coefficient C_T,0 after the step; null on a wing.
          format: double
          type:
          - number
          - 'null'
      required:
      - lift_deficiency
      - effective_angle_of_attack_deg
      - pitch_deg
      - history_settled
      type: object
    PointRecord:
      description: One sweep point for one aerodynamic model.
      properties:
        aerodynamic_roots:
          description: |-
            The roots no structural mode is joined to. Under `aerodynamic_roots: "onsets"` listed
            only at the first and last points, at both ends of every onset's grid bracket and where
            a point could not be certified (empty elsewhere: `all_stable` and `least_damped_root`
            are certified there).
          items:
            $ref: '#/components/schemas/RootRecord'
          type: array
        aerodynamic_roots_listed:
          description: |-
            Whether `aerodynamic_roots` lists this point's roots (always under `"all"`); false: the
            list is empty because the point was certified, not because it has none.
          type: boolean
        all_stable:
          description: |-
            No tracked mode below the damping threshold and no root with Re s above the neutral
            bound.
          type: boolean
        blade_phase:
          oneOf:
          - $ref: '#/components/schemas/BladePhase'
            description: The rotor's inter-blade phase index of this point (null off a rotor).
          - type: 'null'
        least_damped_root:
          oneOf:
          - $ref: '#/components/schemas/LeastDampedRoot'
          - type: 'null'
        modes:
          items:
            $ref: '#/components/schemas/ModeRecord'
          type: array
        percent_nominal:
          format: double
          type:
          - number
          - 'null'
        rotor_speed_rpm:
          format: double
          type:
          - number
          - 'null'
        value:
          description: 'Sweep value: rotor speed [rad/s] or airspeed [m/s].'
          format: double
          type: number
      required:
      - value
      - modes
      - aerodynamic_roots
      - aerodynamic_roots_listed
      - all_stable
      type: object
    PolarPoint:
      additionalProperties: false
      description: One row of a tabulated polar.
      properties:
        alpha_deg:
          format: double
          maximum: 180.0
          minimum: -180.0
          type: number
        lift_coefficient:
          format: double
          type: number
        moment_coefficient:
          description: Moment coefficient about the quarter chord, positive nose-up.
          format: double
          type: number
      required:
      - alpha_deg
      - lift_coefficient
      type: object
    Problem:
      description: RFC 9457 problem details.
      properties:
        detail:
          type: string
        error_count:
          description: For `validation`, how many fields are offending in all.
          format: int64
          minimum: 1
          type:
          - integer
          - 'null'
        errors:
          description: For `validation`, the offending fields (the first 100).
          items:
            $ref: '#/components/schemas/FieldError'
          maxItems: 100
          type:
          - array
          - 'null'
        status:
          format: int32
          minimum: 0
          type: integer
        title:
          type: string
        type:
          description: |-
            `urn:rotorflutter:problem:` followed by one of malformed-json, bad-request, unauthorized,
            unsupported-media-type, not-acceptable, validation, not-found, method-not-allowed,
            conflict, idempotency-key-reused, payload-too-large, timeout, server-timeout, queue-full, unavailable,
            internal, storage-full, storage-unavailable, damaged-result, duplicate-key.
          type: string
      required:
      - type
      - title
      - status
      - detail
      type: object
    Progress:
      properties:
        points_done:
          format: int64
          minimum: 0
          type: integer
        points_total:
          format: int64
          minimum: 0
          type: integer
      required:
      - points_done
      - points_total
      type: object
    Property:
      description: The property a design variable changes.
      enum:
      - flap_stiffness
      - lag_stiffness
      - torsion_stiffness
      - mass
      - torsional_inertia
      - cg_position
      - elastic_axis_position
      - pitch_link_stiffness
      - hinge_offset
      - lag_damper
      - collective
      type: string
    QueueReadiness:
      properties:
        capacity:
          format: int64
          minimum: 0
          type: integer
        queued:
          format: int64
          minimum: 0
          type: integer
        running:
          format: int64
          minimum: 0
          type: integer
      required:
      - queued
      - running
      - capacity
      type: object
    Readiness:
      description: '`/readyz`: ready to take work.'
      properties:
        queue:
          $ref: '#/components/schemas/QueueReadiness'
        status:
          pattern: ^ready$
          type: string
        storage:
          $ref: '#/components/schemas/StorageReadiness'
        workers:
          format: int32
          maximum: 2
          minimum: 1
          type: integer
      required:
      - status
      - workers
      - storage
      - queue
      type: object
    RefinementLevel:
      description: One discretisation the refinement solved an onset in.
      properties:
        mode_count:
          minimum: 0
          type: integer
        strip_count:
          minimum: 0
          type: integer
        value:
          description: The onset there, in the onset's `value` unit; null where the event was lost.
          format: double
          type:
          - number
          - 'null'
      required:
      - strip_count
      - mode_count
      type: object
    ResponseCurve:
      description: 'One curve: a model or a reference, at every frequency.'
      properties:
        label:
          type: string
        name:
          description: '`quasi_steady`, `wagner`, `wagner_inflow`, `wagner_inflow_periodic`, `theodorsen`, `loewy`.'
          type: string
        points:
          items:
            $ref: '#/components/schemas/ResponsePoint'
          type: array
      required:
      - name
      - label
      - points
      type: object
    ResponsePoint:
      description: The loads of one curve at one frequency.
      properties:
        circulatory_lift:
          $ref: '#/components/schemas/Phasor'
          description: 'Circulatory lift over its quasi-steady value: the lift deficiency function.'
        lift:
          $ref: '#/components/schemas/Phasor'
          description: Total lift over the quasi-steady circulatory lift of the motion (q·U·α̂ or q·ω·ĥ).
        moment:
          $ref: '#/components/schemas/Phasor'
          description: Moment about the elastic axis over that lift scale times b.
        periodicity_factor:
          description: The wake periodicity factor P used (Wagner++ only).
          format: double
          type:
          - number
          - 'null'
      required:
      - circulatory_lift
      - lift
      - moment
      type: object
    RootKind:
      description: Whether a root is a structural mode or an aerodynamic lag root.
      enum:
      - structural
      - aerodynamic
      type: string
    RootRecord:
      description: An aerodynamic lag root (not a structural mode).
      properties:
        eigenvalue_imag:
          format: double
          type: number
        eigenvalue_real:
          format: double
          type: number
        structural_participation:
          description: Share of the root's participation factors in the structural states, in [0, 1].
          format: double
          type: number
        unstable:
          description: Re s above the neutral bound (crate::aeroelastic::classification).
          type: boolean
      required:
      - eigenvalue_real
      - eigenvalue_imag
      - structural_participation
      - unstable
      type: object
    Rotor:
      additionalProperties: false
      description: A rotor in hover or axial climb.
      oneOf:
      - properties:
          nominal_rotor_speed_rad_s:
            type: number
          nominal_rotor_speed_rpm:
            type: 'null'
        required:
        - nominal_rotor_speed_rad_s
      - properties:
          nominal_rotor_speed_rad_s:
            type: 'null'
          nominal_rotor_speed_rpm:
            type: number
        required:
        - nominal_rotor_speed_rpm
      properties:
        blade:
          $ref: '#/components/schemas/BladeOrId'
        blade_count:
          format: int32
          maximum: 64
          minimum: 1
          type: integer
        climb_speed_m_s:
          description: Axial climb speed V_c, 0 in hover [m/s].
          format: double
          maximum: 10000.0
          minimum: 0
          type: number
        collective_deg:
          description: Collective pitch θ0 at the blade's zero-twist reference [deg].
          format: double
          maximum: 30.0
          minimum: -20.0
          type: number
        density_kg_m3:
          format: double
          maximum: 10000.0
          minimum: 1e-11
          type: number
        nominal_rotor_speed_rad_s:
          description: Nominal rotor speed Ω_nom [rad/s] (give this or `nominal_rotor_speed_rpm`).
          format: double
          maximum: 100000.0
          minimum: 1e-10
          type:
          - number
          - 'null'
        nominal_rotor_speed_rpm:
          description: Nominal rotor speed [rpm].
          format: double
          maximum: 1000000.0
          minimum: 1e-9
          type:
          - number
          - 'null'
      required:
      - blade
      - blade_count
      type: object
    RotorDefinition:
      additionalProperties: false
      description: |-
        A rotor definition to store (`POST /v1/rotors`): a `Rotor` (its blade inline or by id)
        with an optional `name` shown in listings. The nominal rotor speed is given once, in rad/s
        or in rpm; the radius is the blade's tip radius.
      oneOf:
      - properties:
          nominal_rotor_speed_rad_s:
            type: number
          nominal_rotor_speed_rpm:
            type: 'null'
        required:
        - nominal_rotor_speed_rad_s
      - properties:
          nominal_rotor_speed_rad_s:
            type: 'null'
          nominal_rotor_speed_rpm:
            type: number
        required:
        - nominal_rotor_speed_rpm
      properties:
        blade:
          $ref: '#/components/schemas/BladeOrId'
        blade_count:
          format: int32
          maximum: 64
          minimum: 1
          type: integer
        climb_speed_m_s:
          description: Axial climb speed V_c, 0 in hover [m/s].
          format: double
          maximum: 10000.0
          minimum: 0
          type: number
        collective_deg:
          description: Collective pitch θ0 at the blade's zero-twist reference [deg].
          format: double
          maximum: 30.0
          minimum: -20.0
          type: number
        density_kg_m3:
          format: double
          maximum: 10000.0
          minimum: 1e-11
          type: number
        name:
          description: Shown in listings.
          type: string
        nominal_rotor_speed_rad_s:
          description: Nominal rotor speed Ω_nom [rad/s] (give this or `nominal_rotor_speed_rpm`).
          format: double
          maximum: 100000.0
          minimum: 1e-10
          type:
          - number
          - 'null'
        nominal_rotor_speed_rpm:
          description: Nominal rotor speed [rpm].
          format: double
          maximum: 1000000.0
          minimum: 1e-9
          type:
          - number
          - 'null'
      required:
      - blade
      - blade_count
      type: object
    RotorOrId:
      description: A rotor definition inline, or the id of a stored rotor.
      oneOf:
      - format: uuid
        type: string
      - $ref: '#/components/schemas/Rotor'
    RotorSpeedUnit:
      enum:
      - rad_s
      - rpm
      - percent_nominal
      type: string
    RotorSpeeds:
      additionalProperties: false
      description: 'The rotor speeds: `values`, or `count` evenly spaced from `from` to `to`, in `unit`.'
      properties:
        count:
          maximum: 2000
          minimum: 1
          type:
          - integer
          - 'null'
        from:
          format: double
          maximum: 1000000.0
          minimum: 0
          type:
          - number
          - 'null'
        nominal_rad_s:
          format: double
          maximum: 100000.0
          minimum: 1e-10
          type:
          - number
          - 'null'
        nominal_rpm:
          format: double
          maximum: 1000000.0
          minimum: 1e-9
          type:
          - number
          - 'null'
        to:
          format: double
          maximum: 1000000.0
          minimum: 0
          type:
          - number
          - 'null'
        unit:
          $ref: '#/components/schemas/RotorSpeedUnit'
        values:
          items:
            format: double
            maximum: 1000000.0
            minimum: 0
            type: number
          maxItems: 2000
          minItems: 1
          type:
          - array
          - 'null'
      required:
      - unit
      type: object
    RotorStrip:
      additionalProperties: false
      description: The strip's place on a rotor in hover or axial climb.
      properties:
        blade_count:
          format: int32
          maximum: 64
          minimum: 1
          type: integer
        climb_speed_m_s:
          description: Axial climb speed V_c (0 is hover) [m/s].
          format: double
          maximum: 10000.0
          minimum: 0
          type: number
        radial_station_m:
          description: 'Radius r of the strip; the onset speed is U = Ω·r. Default: the tip (r = R).'
          format: double
          maximum: 1000.0
          minimum: 1e-12
          type:
          - number
          - 'null'
        rotor_radius_m:
          format: double
          maximum: 1000.0
          minimum: 1e-12
          type: number
        rotor_speed_rad_s:
          format: double
          maximum: 100000.0
          minimum: 1e-10
          type: number
      required:
      - blade_count
      - rotor_radius_m
      - rotor_speed_rad_s
      type: object
    Section:
      additionalProperties: false
      description: The airfoil section.
      properties:
        airfoil:
          $ref: '#/components/schemas/Airfoil'
        elastic_axis_a_h:
          description: 'a_h: elastic axis (pitch axis) aft of mid-chord in semichords; default -0.5 (quarter chord).'
          format: double
          maximum: 1.0
          minimum: -1.0
          type: number
        semichord_m:
          format: double
          maximum: 1000.0
          minimum: 1e-12
          type: number
      required:
      - semichord_m
      type: object
    ShapePoint:
      description: |-
        A mode's shape at one station, normalised so that the dominant component's largest
        magnitude along the span is 1 (flap and lag in metres, pitch in radians per unit).
      properties:
        flap_m:
          format: double
          type: number
        lag_m:
          format: double
          type: number
        pitch_rad:
          format: double
          type: number
        radius_m:
          format: double
          type: number
      required:
      - radius_m
      - flap_m
      - pitch_rad
      - lag_m
      type: object
    Solver:
      description: |-
        How each point's structural modes are solved.

        - `Dense`: every Wagner++ periodicity iteration of every mode re-solves the whole
          eigenproblem of A(P) (Hessenberg, Schur QR, vectors): the reference path.
        - `Fast`: one dense solve per point and distinct system (crate::aeroelastic::problem::solution_cache:
          Wagner++'s system at P = 1 is Wagner+'s on the collective and Wagner's off it, found
          solved when those models are in the sweep; the system at P = 1 gives every root
          and each mode's start vector); each mode's periodicity iteration by Newton on the
          reduced problem T(s; P)·q = 0 (n × n, crate::aeroelastic::reduced) from the previous
          point's root, checked by a jump bound, the full system's residual, join and uniqueness,
          with a counted dense fallback (crate::aeroelastic::periodicity). Models without periodicity
          are solved identically on both paths (one dense solve is their floor).
      enum:
      - dense
      - fast
      type: string
    StorageReadiness:
      properties:
        free_bytes:
          description: Free space on the database's file system (null when it cannot be read).
          format: int64
          minimum: 0
          type:
          - integer
          - 'null'
        min_free_bytes:
          description: Below this free space new work is refused.
          format: int64
          minimum: 0
          type: integer
        quota_bytes:
          description: The size quota of the database's content.
          format: int64
          minimum: 0
          type: integer
      required:
      - min_free_bytes
      - quota_bytes
      type: object
    StoredDefinition:
      description: |-
        A stored blade or rotor, its definition as submitted (a rotor's blade reference stays a
        reference).
      properties:
        created_at:
          format: date-time
          type: string
        definition:
          type: object
        id:
          format: uuid
          type: string
        links:
          $ref: '#/components/schemas/DefinitionLinks'
        name:
          type:
          - string
          - 'null'
      required:
      - id
      - created_at
      - definition
      - links
      type: object
    StripTrim:
      additionalProperties: false
      description: 'The trim of a rotor strip: its mean thrust coefficient, or its pitch.'
      properties:
        pitch_deg:
          description: Pitch of the strip [deg]; the steady inflow then follows from momentum theory.
          format: double
          maximum: 30.0
          minimum: -30.0
          type:
          - number
          - 'null'
        thrust_coefficient:
          description: Annulus thrust coefficient C_T,0 of the strip (the paper's Figure 12 gives 0.008263).
          format: double
          maximum: 0.1
          minimum: 1e-6
          type:
          - number
          - 'null'
      type: object
    StudyCounts:
      description: The members' states, counted.
      properties:
        cancelled:
          minimum: 0
          type: integer
        deleted:
          description: Members whose analysis was deleted (DELETE of the analysis, or retention).
          minimum: 0
          type: integer
        failed:
          minimum: 0
          type: integer
        queued:
          minimum: 0
          type: integer
        running:
          minimum: 0
          type: integer
        succeeded:
          minimum: 0
          type: integer
      required:
      - queued
      - running
      - succeeded
      - failed
      - cancelled
      - deleted
      type: object
    StudyLinks:
      properties:
        results:
          type: string
        results_csv:
          type: string
        self:
          type: string
      required:
      - self
      - results
      - results_csv
      type: object
    StudyMemberView:
      description: A member as the study shows it.
      properties:
        analysis_id:
          type: string
        links:
          $ref: '#/components/schemas/MemberLinks'
        status:
          description: The analysis's status, or `deleted`.
          type: string
        variant:
          description: The merge patch, or the grid values by design-variable name.
          type: object
        variant_index:
          format: int64
          type: integer
      required:
      - variant_index
      - variant
      - analysis_id
      - status
      - links
      type: object
    StudyPage:
      description: '`GET /v1/studies`: one page, newest first.'
      properties:
        items:
          items:
            $ref: '#/components/schemas/StudyView'
          type: array
        next:
          description: The next page, when this one was full.
          type:
          - string
          - 'null'
      required:
      - items
      type: object
    StudyRequest:
      additionalProperties: false
      description: '`POST /v1/studies`: a base document and its variants (exactly one of `variants`, `grid`).'
      properties:
        base:
          description: |-
            The analysis document every member starts from (as `POST /v1/analyses` takes it; a
            patch may supply what it leaves out, so it is validated per member).
          type: object
        grid:
          description: A cartesian grid over design variables.
          items:
            $ref: '#/components/schemas/GridAxis'
          maxItems: 8
          minItems: 1
          type:
          - array
          - 'null'
        variants:
          description: JSON Merge Patches (RFC 7396), one member each.
          items:
            type: object
          maxItems: 100
          minItems: 1
          type:
          - array
          - 'null'
      required:
      - base
      type: object
    StudyResults:
      description: '`GET /v1/studies/{id}/results`: the table, one row per variant and onset.'
      properties:
        columns:
          items:
            type: string
          type: array
        done:
          type: boolean
        id:
          type: string
        rows:
          description: One object per row, keyed by `columns` (null when empty).
          items:
            type: object
          type: array
      required:
      - id
      - done
      - columns
      - rows
      type: object
    StudyView:
      description: |-
        The representation of a study (`GET /v1/studies/{id}`, and the list's items without
        `members`).
      properties:
        axes:
          description: The grid's design variables in axis order (empty for patches).
          items:
            type: string
          type: array
        counts:
          $ref: '#/components/schemas/StudyCounts'
        created_at:
          description: RFC 3339.
          type: string
        done:
          type: boolean
        id:
          type: string
        links:
          $ref: '#/components/schemas/StudyLinks'
        member_count:
          format: int64
          type: integer
        members:
          items:
            $ref: '#/components/schemas/StudyMemberView'
          type:
          - array
          - 'null'
        status:
          description: '`queued` (no member started), `running`, or `done` (every member finished).'
          type: string
        variant_form:
          description: '`patches` or `grid`.'
          type: string
      required:
      - id
      - variant_form
      - axes
      - member_count
      - status
      - done
      - counts
      - created_at
      - links
      type: object
    SweepRange:
      additionalProperties: false
      description: '`count` evenly spaced values from `from` to `to` in `unit`.'
      properties:
        count:
          maximum: 2001
          minimum: 2
          type: integer
        from:
          format: double
          maximum: 1000000.0
          minimum: 1e-9
          type: number
        to:
          format: double
          maximum: 1000000.0
          minimum: 1e-9
          type: number
        unit:
          $ref: '#/components/schemas/SweepUnit'
      required:
      - unit
      - from
      - to
      - count
      type: object
    SweepRotor:
      additionalProperties: false
      description: |-
        The rotor an onset target's sweep runs: a flutter sweep's `rotor` without its blade (the
        calibration's blade at the variables' values is its blade).
      properties:
        blade_count:
          format: int32
          minimum: 0
          type: integer
        climb_speed_m_s:
          description: Axial climb speed, 0 in hover [m/s].
          format: double
          type: number
        collective_deg:
          description: Collective pitch of the sweep at the blade's zero-twist reference [deg].
          format: double
          type: number
        density_kg_m3:
          format: double
          type: number
        nominal_rotor_speed_rad_s:
          description: |-
            Nominal rotor speed [rad/s] (give this or `nominal_rotor_speed_rpm`): the onsets'
            `percent_nominal` is of it.
          format: double
          type:
          - number
          - 'null'
        nominal_rotor_speed_rpm:
          format: double
          type:
          - number
          - 'null'
      required:
      - blade_count
      type: object
    SweepUnit:
      description: Unit of the sweep range.
      enum:
      - percent_nominal
      - rad_s
      - rpm
      - m_s
      type: string
    SystemSource:
      description: The model and inter-blade phase index (none off a rotor) whose sweep a copy repeats.
      properties:
        aero_model:
          $ref: '#/components/schemas/AeroModel'
        blade_phase:
          format: int32
          minimum: 0
          type:
          - integer
          - 'null'
      required:
      - aero_model
      type: object
    Target:
      additionalProperties: false
      description: 'One measured frequency: in vacuo, or under an aerodynamic model.'
      properties:
        aero_model:
          oneOf:
          - $ref: '#/components/schemas/AeroModel'
            description: |-
              Absent: in vacuo. A model the `flutter_sweep` section runs: the frequency is read on
              the section's rotor at this speed under it (docs/MODEL.md §5.10).
          - type: 'null'
        frequency:
          description: |-
            The measured frequency (in vacuo, or the damped frequency under `aero_model`), in
            `frequency_unit`.
          format: double
          maximum: 1000000.0
          minimum: 1e-9
          type: number
        frequency_unit:
          $ref: '#/components/schemas/FrequencyUnit'
        inter_blade_phase_index:
          description: 'With `aero_model`: 0 … N_b − 1 (default 0, the collective).'
          format: int32
          minimum: 0
          type:
          - integer
          - 'null'
        mode:
          description: |-
            The mode's name as the `modes` analysis gives it at this rotor speed (F1, L1, T1, …),
            or under `aero_model` the tracked mode's name at this point of the section's rotor.
          type: string
        rotor_speed:
          format: double
          maximum: 1000000.0
          minimum: 0
          type: number
        rotor_speed_unit:
          $ref: '#/components/schemas/RotorSpeedUnit'
        weight:
          description: Weight of the relative residual (default 1).
          format: double
          maximum: 1000000.0
          minimum: 1e-9
          type: number
      required:
      - mode
      - rotor_speed
      - rotor_speed_unit
      - frequency
      - frequency_unit
      type: object
    TargetResult:
      properties:
        aero_model:
          oneOf:
          - $ref: '#/components/schemas/AeroModel'
            description: 'Under a model: the model and index the frequency is read at (absent in vacuo).'
          - type: 'null'
        fitted:
          format: double
          type: number
        frequency_unit:
          $ref: '#/components/schemas/FrequencyUnit'
        inter_blade_phase_index:
          format: int32
          minimum: 0
          type:
          - integer
          - 'null'
        mode:
          type: string
        relative_residual:
          description: (fitted − target)/target.
          format: double
          type: number
        residual:
          description: fitted − target, in `frequency_unit`.
          format: double
          type: number
        rotor_speed_rad_s:
          format: double
          type: number
        start:
          format: double
          type: number
        target:
          description: 'In `frequency_unit`: the measured value, the first-guess blade''s and the fitted blade''s.'
          format: double
          type: number
        weight:
          format: double
          type: number
      required:
      - mode
      - rotor_speed_rad_s
      - frequency_unit
      - weight
      - target
      - start
      - fitted
      - residual
      - relative_residual
      type: object
    TypicalSection:
      additionalProperties: false
      description: Two-degree-of-freedom heave-pitch section.
      properties:
        airfoil:
          oneOf:
          - $ref: '#/components/schemas/Airfoil'
          - type: 'null'
        elastic_axis_a_h:
          description: 'a_h: elastic axis aft of mid-chord in semichords.'
          format: double
          maximum: 1.0
          minimum: -1.0
          type: number
        mass_per_length_kg_m:
          format: double
          maximum: 10000.0
          minimum: 1e-11
          type:
          - number
          - 'null'
        mass_ratio:
          description: μ = m / (π ρ b²); give this or `mass_per_length_kg_m`.
          format: double
          maximum: 1000000.0
          minimum: 1e-9
          type:
          - number
          - 'null'
        pitch_frequency_rad_s:
          description: ω_α, uncoupled pitch frequency about the EA.
          format: double
          maximum: 100000.0
          minimum: 1e-10
          type: number
        plunge_frequency_rad_s:
          description: ω_h, uncoupled plunge frequency.
          format: double
          maximum: 100000.0
          minimum: 1e-10
          type: number
        radius_of_gyration_squared:
          description: 'r_α²: squared radius of gyration about the EA in semichords².'
          format: double
          maximum: 1000000.0
          minimum: 1e-9
          type: number
        semichord_m:
          format: double
          maximum: 1000.0
          minimum: 1e-12
          type: number
        static_unbalance_x_alpha:
          description: 'x_α: CG aft of the EA in semichords.'
          format: double
          type: number
        structural_damping_ratio:
          description: Viscous damping ratio of each uncoupled spring (default 0).
          format: double
          maximum: 0.999
          minimum: 0.0
          type: number
        type:
          const: typical_section
          type: string
      required:
      - type
      - semichord_m
      - elastic_axis_a_h
      - static_unbalance_x_alpha
      - radius_of_gyration_squared
      - plunge_frequency_rad_s
      - pitch_frequency_rad_s
      type: object
    WorkPair:
      description: |-
        The aerodynamic work per cycle of one pair of modes in the unstable eigenvector
        (crate::aeroelastic::work): destabilising positive; `share` of the sum of the positive
        (destabilising) pair works, 0 for a stabilising pair. The same mode twice is that mode's
        own aerodynamic damping.
      properties:
        modes:
          items:
            type: string
          type: array
        share:
          format: double
          type: number
        work:
          format: double
          type: number
      required:
      - modes
      - work
      - share
      type: object
  securitySchemes:
    bearerAuth:
      description: The token the server was started with; required only when one is configured.
      scheme: bearer
      type: http
info:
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

    The request schemas carry the bounds the service enforces (generated from the validators'
    own constants). Rules between fields that JSON Schema cannot state (stations in increasing
    radius, a hinge inside the blade root, `from` below `to`, an inter-blade phase below the
    blade count, the admission bound on an analysis's estimated cost, a reference to a stored
    definition that exists) are checked by the service, which answers `422` naming the fields.
  license:
    identifier: MIT OR Apache-2.0
    name: MIT OR Apache-2.0
  summary: Rotor-blade flutter assessment with indicial aerodynamics, as a web service.
  title: rotorflutter
  version: 0.1.0
openapi: 3.1.0
paths:
  /healthz:
    get:
      description: Answers while the process serves HTTP.
      operationId: healthz
      responses:
        '200':
          content:
            application/json:
              schema:
                $ref: '#/components/schemas/Health'
          description: The process is alive.
        '400':
          $ref: '#/components/responses/BadRequest'
        '406':
          $ref: '#/components/responses/NotAcceptable'
        '408':
          $ref: '#/components/responses/RequestTimeout'
        '413':
          $ref: '#/components/responses/PayloadTooLarge'
        '503':
          $ref: '#/components/responses/ServerTimeout'
      security: []
      summary: Liveness
      tags:
      - operation
  /openapi.yaml:
    get:
      operationId: openapi
      responses:
        '200':
          content:
            application/yaml:
              schema:
                $ref: '#/components/schemas/OpenApiDocument'
          description: The OpenAPI description of the API (this file, as YAML).
        '400':
          $ref: '#/components/responses/BadRequest'
        '401':
          $ref: '#/components/responses/Unauthorized'
        '406':
          $ref: '#/components/responses/NotAcceptable'
        '408':
          $ref: '#/components/responses/RequestTimeout'
        '413':
          $ref: '#/components/responses/PayloadTooLarge'
        '500':
          $ref: '#/components/responses/Internal'
        '503':
          $ref: '#/components/responses/ServerTimeout'
      summary: This document
      tags:
      - operation
  /readyz:
    get:
      description: Ready when the database answers and can be written, its file is still the one the service opened, its file system keeps the configured free space, no write failed in the last few seconds, every worker thread runs and the service is not shutting down. Otherwise `503` (`unavailable`) whose detail says why, with `Retry-After`.
      operationId: readyz
      responses:
        '200':
          content:
            application/json:
              schema:
                $ref: '#/components/schemas/Readiness'
          description: Ready to take work.
        '400':
          $ref: '#/components/responses/BadRequest'
        '406':
          $ref: '#/components/responses/NotAcceptable'
        '408':
          $ref: '#/components/responses/RequestTimeout'
        '413':
          $ref: '#/components/responses/PayloadTooLarge'
        '503':
          $ref: '#/components/responses/Unavailable'
      security: []
      summary: Readiness
      tags:
      - operation
  /v1/analyses:
    get:
      operationId: listAnalyses
      parameters:
      - description: Items per page (default 20).
        in: query
        name: limit
        required: false
        schema:
          format: int64
          maximum: 100
          minimum: 1
          type: integer
      - description: The id of the last item of the previous page (see `next`); anything that is not an id is a 400.
        in: query
        name: before
        required: false
        schema:
          format: uuid
          type: string
      responses:
        '200':
          content:
            application/json:
              schema:
                $ref: '#/components/schemas/AnalysisPage'
          description: One page.
        '400':
          $ref: '#/components/responses/BadRequest'
        '401':
          $ref: '#/components/responses/Unauthorized'
        '406':
          $ref: '#/components/responses/NotAcceptable'
        '408':
          $ref: '#/components/responses/RequestTimeout'
        '413':
          $ref: '#/components/responses/PayloadTooLarge'
        '503':
          $ref: '#/components/responses/ServerTimeout'
      summary: List analyses, newest first
      tags:
      - analyses
    post:
      description: |-
        The body is an analysis document, the same that `rotorflutter run` takes; a blade or rotor may be inline or referenced by the id of a stored definition. The document is validated before it is queued (every offending field is reported at once).

        `202` means the submission is committed to the database. A submission whose canonical input (keys sorted, references resolved) equals that of an analysis that already succeeded reuses the stored result: it is answered `succeeded` at once with `reused_result: true`. With an `Idempotency-Key`, a retry of the same request answers the analysis of the first (header `Idempotent-Replayed: true`); the same key with a different body is a `422`.
      operationId: submitAnalysis
      parameters:
      - description: A client-chosen key (1-255 visible ASCII characters) that makes retries safe.
        in: header
        name: Idempotency-Key
        required: false
        schema:
          pattern: ^[!-~]{1,255}$
          type:
          - string
          - 'null'
      requestBody:
        content:
          application/json:
            examples:
              flutter-sweep-hp1:
                summary: Flutter sweep of the HP-1 typical section over airspeed (examples/typical-section-hp1.json)
                value:
                  aero_models:
                  - quasi_steady
                  - wagner
                  analysis: flutter_sweep
                  blade:
                    elastic_axis_a_h: -0.2
                    mass_ratio: 20.0
                    pitch_frequency_rad_s: 1.0
                    plunge_frequency_rad_s: 0.4
                    radius_of_gyration_squared: 0.24
                    semichord_m: 1.0
                    static_unbalance_x_alpha: 0.1
                    type: typical_section
                  density_kg_m3: 1.225
                  sweep:
                    count: 51
                    from: 0.5
                    to: 3.0
                    unit: m_s
              frequency-response:
                summary: Harmonic pitch oscillation against reduced frequency (paper Figure 5)
                value:
                  aero_models:
                  - quasi_steady
                  - wagner
                  airspeed_m_s: 50.0
                  analysis: frequency_response
                  frequencies:
                    axis: reduced_frequency
                    count: 100
                    from: 0.01
                    to: 1.0
                  motion: pitch
                  section:
                    elastic_axis_a_h: -0.5
                    semichord_m: 0.5
              modes-fan-plot:
                summary: Fan plot of a uniform hingeless beam (examples/uniform-rotating-beam.json)
                value:
                  analysis: modes
                  blade:
                    element_count: 24
                    mode_count: 6
                    root:
                      type: hingeless
                    stations:
                    - center_of_gravity_chord_fraction: 0.25
                      chord_m: 0.05
                      elastic_axis_chord_fraction: 0.25
                      flap_stiffness_n_m2: 1.0
                      lag_stiffness_n_m2: 10.0
                      mass_per_length_kg_m: 1.0
                      radius_m: 0.0
                      torsion_stiffness_n_m2: 100.0
                      torsional_inertia_kg_m: 0.00001
                      twist_deg: 0.0
                    - center_of_gravity_chord_fraction: 0.25
                      chord_m: 0.05
                      elastic_axis_chord_fraction: 0.25
                      flap_stiffness_n_m2: 1.0
                      lag_stiffness_n_m2: 10.0
                      mass_per_length_kg_m: 1.0
                      radius_m: 1.0
                      torsion_stiffness_n_m2: 100.0
                      torsional_inertia_kg_m: 0.00001
                      twist_deg: 0.0
                    type: distributed
                  rotor_speeds:
                    count: 13
                    from: 0.0
                    to: 12.0
                    unit: rad_s
              pitch-step-rotor:
                summary: Pitch step of a four-bladed rotor's tip strip, Wagner++ (paper Table 3)
                value:
                  aero_model: wagner_inflow_periodic
                  analysis: pitch_step
                  density_kg_m3: 1.225
                  pitch_step_deg: 6.0
                  rotor_strip:
                    blade_count: 4
                    radial_station_m: 1.0
                    rotor_radius_m: 1.0
                    rotor_speed_rad_s: 62.83
                  section:
                    elastic_axis_a_h: -0.5
                    semichord_m: 0.05
              pitch-step-wing:
                summary: Pitch step of a wing section, Wagner aerodynamics (paper Figure 11)
                value:
                  aero_model: wagner
                  airspeed_m_s: 62.83
                  analysis: pitch_step
                  duration_s: 0.5
                  pitch_step_deg: 6.0
                  section:
                    elastic_axis_a_h: -0.5
                    semichord_m: 0.05
            schema:
              $ref: '#/components/schemas/AnalysisDocument'
        required: true
      responses:
        '202':
          content:
            application/json:
              schema:
                $ref: '#/components/schemas/Analysis'
          description: Accepted (committed); poll the `Location`.
          headers:
            Idempotent-Replayed:
              description: Present (`true`) when this answers a retry with a known Idempotency-Key.
              schema:
                type: string
            Location:
              description: The path of the created resource.
              schema:
                type: string
        '400':
          $ref: '#/components/responses/BadRequest'
        '401':
          $ref: '#/components/responses/Unauthorized'
        '406':
          $ref: '#/components/responses/NotAcceptable'
        '408':
          $ref: '#/components/responses/RequestTimeout'
        '413':
          $ref: '#/components/responses/PayloadTooLarge'
        '415':
          $ref: '#/components/responses/UnsupportedMediaType'
        '422':
          $ref: '#/components/responses/ValidationFailed'
        '503':
          $ref: '#/components/responses/QueueFull'
        '507':
          $ref: '#/components/responses/StorageFull'
      summary: Submit an analysis
      tags:
      - analyses
  /v1/analyses/{id}:
    delete:
      description: 'A queued analysis is cancelled at once (`200`, status `cancelled`). A running one stops at its next point (`202`, `cancel_requested: true`; poll until `cancelled`). Cancelling a cancelled analysis again answers `200`. A succeeded or failed analysis is deleted with its stored results (`204`; afterwards the analysis is `404`; a result that another analysis of the same input refers to stays for that analysis).'
      operationId: cancelAnalysis
      parameters:
      - description: A UUID as the service issued it.
        in: path
        name: id
        required: true
        schema:
          format: uuid
          type: string
      responses:
        '200':
          content:
            application/json:
              schema:
                $ref: '#/components/schemas/Analysis'
          description: Cancelled.
        '202':
          content:
            application/json:
              schema:
                $ref: '#/components/schemas/Analysis'
          description: Cancellation requested; the worker stops at its next point.
        '204':
          description: The finished analysis and its stored results were deleted.
        '400':
          $ref: '#/components/responses/BadRequest'
        '401':
          $ref: '#/components/responses/Unauthorized'
        '404':
          $ref: '#/components/responses/NotFound'
        '406':
          $ref: '#/components/responses/NotAcceptable'
        '408':
          $ref: '#/components/responses/RequestTimeout'
        '413':
          $ref: '#/components/responses/PayloadTooLarge'
        '503':
          $ref: '#/components/responses/StorageUnavailable'
        '507':
          $ref: '#/components/responses/StorageFull'
      summary: Cancel an analysis
      tags:
      - analyses
    get:
      description: 'With `wait`, a long-poll: answers as soon as the analysis reaches a terminal status (`succeeded`, `failed`, `cancelled`), or when `wait` seconds have passed, with its status then. `wait` is capped by the server''s configured maximum (60 s by default). At most half the connection limit of long-polls wait at once; beyond that a long-poll is `503` with `Retry-After`.'
      operationId: getAnalysis
      parameters:
      - description: A UUID as the service issued it.
        in: path
        name: id
        required: true
        schema:
          format: uuid
          type: string
      - description: Seconds to wait for a terminal status (a non-negative number).
        in: query
        name: wait
        required: false
        schema:
          format: double
          minimum: 0
          type: number
      responses:
        '200':
          content:
            application/json:
              schema:
                $ref: '#/components/schemas/Analysis'
          description: The analysis.
        '400':
          $ref: '#/components/responses/BadRequest'
        '401':
          $ref: '#/components/responses/Unauthorized'
        '404':
          $ref: '#/components/responses/NotFound'
        '406':
          $ref: '#/components/responses/NotAcceptable'
        '408':
          $ref: '#/components/responses/RequestTimeout'
        '413':
          $ref: '#/components/responses/PayloadTooLarge'
        '500':
          $ref: '#/components/responses/DamagedResult'
        '503':
          $ref: '#/components/responses/Unavailable'
      summary: Status, progress, timestamps and error of an analysis
      tags:
      - analyses
  /v1/analyses/{id}/onsets:
    get:
      description: For the kinds that find flutter onsets (`flutter_sweep`; an empty list when no mode crosses the threshold). Other kinds answer `404` with a detail that says so.
      operationId: getOnsets
      parameters:
      - description: A UUID as the service issued it.
        in: path
        name: id
        required: true
        schema:
          format: uuid
          type: string
      responses:
        '200':
          content:
            application/json:
              schema:
                $ref: '#/components/schemas/Onsets'
          description: The onsets.
        '400':
          $ref: '#/components/responses/BadRequest'
        '401':
          $ref: '#/components/responses/Unauthorized'
        '404':
          $ref: '#/components/responses/NotFound'
        '406':
          $ref: '#/components/responses/NotAcceptable'
        '408':
          $ref: '#/components/responses/RequestTimeout'
        '409':
          $ref: '#/components/responses/Conflict'
        '413':
          $ref: '#/components/responses/PayloadTooLarge'
        '500':
          $ref: '#/components/responses/DamagedResult'
        '503':
          $ref: '#/components/responses/ServerTimeout'
      summary: The flutter onsets of a sweep
      tags:
      - analyses
  /v1/analyses/{id}/plot.svg:
    get:
      description: 'A flutter sweep: frequency and damping ratio against the sweep parameter, one line per tracked mode, one panel pair per aerodynamic model, flutter onsets marked, the zero damping line and (rotors) the nominal speed and n/rev lines. A fan plot: the Campbell diagram. A section response: amplitude and phase, or the pitch-step history. Rendered once when the analysis succeeds.'
      operationId: getPlotSvg
      parameters:
      - description: A UUID as the service issued it.
        in: path
        name: id
        required: true
        schema:
          format: uuid
          type: string
      responses:
        '200':
          content:
            image/svg+xml:
              schema:
                type: string
          description: The picture.
        '400':
          $ref: '#/components/responses/BadRequest'
        '401':
          $ref: '#/components/responses/Unauthorized'
        '404':
          $ref: '#/components/responses/NotFound'
        '406':
          $ref: '#/components/responses/NotAcceptable'
        '408':
          $ref: '#/components/responses/RequestTimeout'
        '409':
          $ref: '#/components/responses/Conflict'
        '413':
          $ref: '#/components/responses/PayloadTooLarge'
        '500':
          $ref: '#/components/responses/DamagedResult'
        '503':
          $ref: '#/components/responses/ServerTimeout'
      summary: The result as an SVG picture
      tags:
      - analyses
  /v1/analyses/{id}/results:
    get:
      description: Content negotiation by `Accept` (q-values honoured; JSON when absent). The CSV is the table of the output contract, header line first, stored at completion.
      operationId: getResults
      parameters:
      - description: A UUID as the service issued it.
        in: path
        name: id
        required: true
        schema:
          format: uuid
          type: string
      responses:
        '200':
          content:
            application/json:
              schema:
                $ref: '#/components/schemas/AnalysisOutput'
            text/csv:
              schema:
                type: string
          description: The results.
          headers:
            Vary:
              description: '`accept`: the representation depends on it.'
              schema:
                type: string
        '400':
          $ref: '#/components/responses/BadRequest'
        '401':
          $ref: '#/components/responses/Unauthorized'
        '404':
          $ref: '#/components/responses/NotFound'
        '406':
          $ref: '#/components/responses/NotAcceptable'
        '408':
          $ref: '#/components/responses/RequestTimeout'
        '409':
          $ref: '#/components/responses/Conflict'
        '413':
          $ref: '#/components/responses/PayloadTooLarge'
        '500':
          $ref: '#/components/responses/DamagedResult'
        '503':
          $ref: '#/components/responses/ServerTimeout'
      summary: 'The results, as JSON or (with Accept: text/csv) CSV'
      tags:
      - analyses
  /v1/analyses/{id}/results.csv:
    get:
      operationId: getResultsCsv
      parameters:
      - description: A UUID as the service issued it.
        in: path
        name: id
        required: true
        schema:
          format: uuid
          type: string
      responses:
        '200':
          content:
            text/csv:
              schema:
                type: string
          description: The CSV table, header line first.
        '400':
          $ref: '#/components/responses/BadRequest'
        '401':
          $ref: '#/components/responses/Unauthorized'
        '404':
          $ref: '#/components/responses/NotFound'
        '406':
          $ref: '#/components/responses/NotAcceptable'
        '408':
          $ref: '#/components/responses/RequestTimeout'
        '409':
          $ref: '#/components/responses/Conflict'
        '413':
          $ref: '#/components/responses/PayloadTooLarge'
        '500':
          $ref: '#/components/responses/DamagedResult'
        '503':
          $ref: '#/components/responses/ServerTimeout'
      summary: The results as CSV
      tags:
      - analyses
  /v1/blades:
    get:
      operationId: listBlades
      parameters:
      - description: Items per page (default 20).
        in: query
        name: limit
        required: false
        schema:
          format: int64
          maximum: 100
          minimum: 1
          type: integer
      - description: The id of the last item of the previous page (see `next`); anything that is not an id is a 400.
        in: query
        name: before
        required: false
        schema:
          format: uuid
          type: string
      responses:
        '200':
          content:
            application/json:
              schema:
                $ref: '#/components/schemas/DefinitionPage'
          description: One page.
        '400':
          $ref: '#/components/responses/BadRequest'
        '401':
          $ref: '#/components/responses/Unauthorized'
        '406':
          $ref: '#/components/responses/NotAcceptable'
        '408':
          $ref: '#/components/responses/RequestTimeout'
        '413':
          $ref: '#/components/responses/PayloadTooLarge'
        '503':
          $ref: '#/components/responses/ServerTimeout'
      summary: List stored blades, newest first
      tags:
      - definitions
    post:
      description: 'Validated on the way in; analyses and rotors then reference it by id (`"blade": "<id>"`). An optional string `name` in the definition is shown in listings.'
      operationId: createBlade
      requestBody:
        content:
          application/json:
            examples:
              uniform-hingeless:
                summary: A uniform hingeless beam by distributed properties (examples/uniform-rotating-beam.json)
                value:
                  element_count: 24
                  mode_count: 6
                  name: uniform-hingeless
                  root:
                    type: hingeless
                  stations:
                  - center_of_gravity_chord_fraction: 0.25
                    chord_m: 0.05
                    elastic_axis_chord_fraction: 0.25
                    flap_stiffness_n_m2: 1.0
                    lag_stiffness_n_m2: 10.0
                    mass_per_length_kg_m: 1.0
                    radius_m: 0.0
                    torsion_stiffness_n_m2: 100.0
                    torsional_inertia_kg_m: 0.00001
                    twist_deg: 0.0
                  - center_of_gravity_chord_fraction: 0.25
                    chord_m: 0.05
                    elastic_axis_chord_fraction: 0.25
                    flap_stiffness_n_m2: 1.0
                    lag_stiffness_n_m2: 10.0
                    mass_per_length_kg_m: 1.0
                    radius_m: 1.0
                    torsion_stiffness_n_m2: 100.0
                    torsional_inertia_kg_m: 0.00001
                    twist_deg: 0.0
                  type: distributed
            schema:
              $ref: '#/components/schemas/NamedBlade'
        required: true
      responses:
        '201':
          content:
            application/json:
              schema:
                $ref: '#/components/schemas/StoredDefinition'
          description: Stored.
          headers:
            Location:
              description: The path of the created resource.
              schema:
                type: string
        '400':
          $ref: '#/components/responses/BadRequest'
        '401':
          $ref: '#/components/responses/Unauthorized'
        '406':
          $ref: '#/components/responses/NotAcceptable'
        '408':
          $ref: '#/components/responses/RequestTimeout'
        '413':
          $ref: '#/components/responses/PayloadTooLarge'
        '415':
          $ref: '#/components/responses/UnsupportedMediaType'
        '422':
          $ref: '#/components/responses/ValidationFailed'
        '503':
          $ref: '#/components/responses/StorageUnavailable'
        '507':
          $ref: '#/components/responses/StorageFull'
      summary: Store a blade definition
      tags:
      - definitions
  /v1/blades/{id}:
    get:
      operationId: getBlade
      parameters:
      - description: A UUID as the service issued it.
        in: path
        name: id
        required: true
        schema:
          format: uuid
          type: string
      responses:
        '200':
          content:
            application/json:
              schema:
                $ref: '#/components/schemas/StoredDefinition'
          description: The blade.
        '400':
          $ref: '#/components/responses/BadRequest'
        '401':
          $ref: '#/components/responses/Unauthorized'
        '404':
          $ref: '#/components/responses/NotFound'
        '406':
          $ref: '#/components/responses/NotAcceptable'
        '408':
          $ref: '#/components/responses/RequestTimeout'
        '413':
          $ref: '#/components/responses/PayloadTooLarge'
        '503':
          $ref: '#/components/responses/ServerTimeout'
      summary: A stored blade
      tags:
      - definitions
  /v1/rotors:
    get:
      operationId: listRotors
      parameters:
      - description: Items per page (default 20).
        in: query
        name: limit
        required: false
        schema:
          format: int64
          maximum: 100
          minimum: 1
          type: integer
      - description: The id of the last item of the previous page (see `next`); anything that is not an id is a 400.
        in: query
        name: before
        required: false
        schema:
          format: uuid
          type: string
      responses:
        '200':
          content:
            application/json:
              schema:
                $ref: '#/components/schemas/DefinitionPage'
          description: One page.
        '400':
          $ref: '#/components/responses/BadRequest'
        '401':
          $ref: '#/components/responses/Unauthorized'
        '406':
          $ref: '#/components/responses/NotAcceptable'
        '408':
          $ref: '#/components/responses/RequestTimeout'
        '413':
          $ref: '#/components/responses/PayloadTooLarge'
        '503':
          $ref: '#/components/responses/ServerTimeout'
      summary: List stored rotors, newest first
      tags:
      - definitions
    post:
      description: 'A blade (inline or `"blade": "<id>"`) with blade count, radius, nominal rotor speed, collective, density and climb speed. Analyses reference it by id (`"rotor": "<id>"`).'
      operationId: createRotor
      requestBody:
        content:
          application/json:
            examples:
              four-bladed:
                summary: A four-bladed rotor with its blade inline (or the id of a stored blade)
                value:
                  blade:
                    element_count: 24
                    mode_count: 6
                    root:
                      type: hingeless
                    stations:
                    - center_of_gravity_chord_fraction: 0.25
                      chord_m: 0.05
                      elastic_axis_chord_fraction: 0.25
                      flap_stiffness_n_m2: 1.0
                      lag_stiffness_n_m2: 10.0
                      mass_per_length_kg_m: 1.0
                      radius_m: 0.0
                      torsion_stiffness_n_m2: 100.0
                      torsional_inertia_kg_m: 0.00001
                      twist_deg: 0.0
                    - center_of_gravity_chord_fraction: 0.25
                      chord_m: 0.05
                      elastic_axis_chord_fraction: 0.25
                      flap_stiffness_n_m2: 1.0
                      lag_stiffness_n_m2: 10.0
                      mass_per_length_kg_m: 1.0
                      radius_m: 1.0
                      torsion_stiffness_n_m2: 100.0
                      torsional_inertia_kg_m: 0.00001
                      twist_deg: 0.0
                    type: distributed
                  blade_count: 4
                  climb_speed_m_s: 0.0
                  collective_deg: 8.0
                  density_kg_m3: 1.225
                  name: demo-rotor
                  nominal_rotor_speed_rad_s: 40.0
            schema:
              $ref: '#/components/schemas/RotorDefinition'
        required: true
      responses:
        '201':
          content:
            application/json:
              schema:
                $ref: '#/components/schemas/StoredDefinition'
          description: Stored.
          headers:
            Location:
              description: The path of the created resource.
              schema:
                type: string
        '400':
          $ref: '#/components/responses/BadRequest'
        '401':
          $ref: '#/components/responses/Unauthorized'
        '406':
          $ref: '#/components/responses/NotAcceptable'
        '408':
          $ref: '#/components/responses/RequestTimeout'
        '413':
          $ref: '#/components/responses/PayloadTooLarge'
        '415':
          $ref: '#/components/responses/UnsupportedMediaType'
        '422':
          $ref: '#/components/responses/ValidationFailed'
        '503':
          $ref: '#/components/responses/StorageUnavailable'
        '507':
          $ref: '#/components/responses/StorageFull'
      summary: Store a rotor definition
      tags:
      - definitions
  /v1/rotors/{id}:
    get:
      operationId: getRotor
      parameters:
      - description: A UUID as the service issued it.
        in: path
        name: id
        required: true
        schema:
          format: uuid
          type: string
      responses:
        '200':
          content:
            application/json:
              schema:
                $ref: '#/components/schemas/StoredDefinition'
          description: The rotor.
        '400':
          $ref: '#/components/responses/BadRequest'
        '401':
          $ref: '#/components/responses/Unauthorized'
        '404':
          $ref: '#/components/responses/NotFound'
        '406':
          $ref: '#/components/responses/NotAcceptable'
        '408':
          $ref: '#/components/responses/RequestTimeout'
        '413':
          $ref: '#/components/responses/PayloadTooLarge'
        '503':
          $ref: '#/components/responses/ServerTimeout'
      summary: A stored rotor
      tags:
      - definitions
  /v1/studies:
    get:
      operationId: listStudies
      parameters:
      - description: Items per page (default 20).
        in: query
        name: limit
        required: false
        schema:
          format: int64
          maximum: 100
          minimum: 1
          type: integer
      - description: The id of the last item of the previous page (see `next`); anything that is not an id is a 400.
        in: query
        name: before
        required: false
        schema:
          format: uuid
          type: string
      responses:
        '200':
          content:
            application/json:
              schema:
                $ref: '#/components/schemas/StudyPage'
          description: One page.
        '400':
          $ref: '#/components/responses/BadRequest'
        '401':
          $ref: '#/components/responses/Unauthorized'
        '406':
          $ref: '#/components/responses/NotAcceptable'
        '408':
          $ref: '#/components/responses/RequestTimeout'
        '413':
          $ref: '#/components/responses/PayloadTooLarge'
        '503':
          $ref: '#/components/responses/ServerTimeout'
      summary: List studies, newest first (without their member lists)
      tags:
      - studies
    post:
      description: |-
        One request queues a set of variants of a base analysis document, each as an ordinary analysis: `variants`, a list of JSON Merge Patches (RFC 7396) applied to `base` one member each, or `grid`, axes over the base's `design_variables` (a `flutter_sweep`'s), whose cartesian product (last axis fastest) gives the members. An axis naming a design variable the base does not define gives its `property` (and `operation`, `span_range`).

        Every member is validated, cost-bounded and reused exactly as a `POST /v1/analyses` submission; at most 100 members, no more than the queue holds, and an estimated computing time of at most ten times the per-analysis limit. The study is committed whole or not at all (`503` when the queue cannot take its members now). A problem is named by JSON pointer into the study request: `/variants/3/sweep/count` for a patch that makes member 3 invalid; `/base/...`, with the grid member's values in the message, for a grid member. `Idempotency-Key` works as for analyses.
      operationId: submitStudy
      parameters:
      - description: A client-chosen key (1-255 visible ASCII characters) that makes retries safe.
        in: header
        name: Idempotency-Key
        required: false
        schema:
          pattern: ^[!-~]{1,255}$
          type:
          - string
          - 'null'
      requestBody:
        content:
          application/json:
            schema:
              $ref: '#/components/schemas/StudyRequest'
        required: true
      responses:
        '202':
          content:
            application/json:
              schema:
                $ref: '#/components/schemas/StudyView'
          description: Accepted (every member committed); poll the `Location`.
          headers:
            Idempotent-Replayed:
              description: Present (`true`) when this answers a retry with a known Idempotency-Key.
              schema:
                type: string
            Location:
              description: The path of the created resource.
              schema:
                type: string
        '400':
          $ref: '#/components/responses/BadRequest'
        '401':
          $ref: '#/components/responses/Unauthorized'
        '406':
          $ref: '#/components/responses/NotAcceptable'
        '408':
          $ref: '#/components/responses/RequestTimeout'
        '413':
          $ref: '#/components/responses/PayloadTooLarge'
        '415':
          $ref: '#/components/responses/UnsupportedMediaType'
        '422':
          $ref: '#/components/responses/ValidationFailed'
        '503':
          $ref: '#/components/responses/QueueFull'
        '507':
          $ref: '#/components/responses/StorageFull'
      summary: Submit a design study (a base document and its variants)
      tags:
      - studies
  /v1/studies/{id}:
    delete:
      description: Queued members are cancelled at once, running ones stop at their next point; finished members and their results stay. `202` when a running member was asked to stop.
      operationId: cancelStudy
      parameters:
      - description: A UUID as the service issued it.
        in: path
        name: id
        required: true
        schema:
          format: uuid
          type: string
      responses:
        '200':
          content:
            application/json:
              schema:
                $ref: '#/components/schemas/StudyView'
          description: Every unfinished member is cancelled.
        '202':
          content:
            application/json:
              schema:
                $ref: '#/components/schemas/StudyView'
          description: Running members were asked to stop.
        '400':
          $ref: '#/components/responses/BadRequest'
        '401':
          $ref: '#/components/responses/Unauthorized'
        '404':
          $ref: '#/components/responses/NotFound'
        '406':
          $ref: '#/components/responses/NotAcceptable'
        '408':
          $ref: '#/components/responses/RequestTimeout'
        '413':
          $ref: '#/components/responses/PayloadTooLarge'
        '503':
          $ref: '#/components/responses/StorageUnavailable'
        '507':
          $ref: '#/components/responses/StorageFull'
      summary: Cancel every unfinished member
      tags:
      - studies
    get:
      operationId: getStudy
      parameters:
      - description: A UUID as the service issued it.
        in: path
        name: id
        required: true
        schema:
          format: uuid
          type: string
      responses:
        '200':
          content:
            application/json:
              schema:
                $ref: '#/components/schemas/StudyView'
          description: The study; `done` when every member is finished.
        '400':
          $ref: '#/components/responses/BadRequest'
        '401':
          $ref: '#/components/responses/Unauthorized'
        '404':
          $ref: '#/components/responses/NotFound'
        '406':
          $ref: '#/components/responses/NotAcceptable'
        '408':
          $ref: '#/components/responses/RequestTimeout'
        '413':
          $ref: '#/components/responses/PayloadTooLarge'
        '503':
          $ref: '#/components/responses/ServerTimeout'
      summary: A study's status, counts per state and members
      tags:
      - studies
  /v1/studies/{id}/results:
    get:
      description: 'One row per variant and onset (one row with empty onset fields for a member without onsets, or not finished yet: `status` tells), keyed by `columns`: `variant_index`, the variant (`patch`, or `value[<name>]` per grid axis), `analysis_id`, `status`, `aero_model`, `blade_phase`, `kind`, `mode`, `parameter`, `onset_value`, `percent_nominal`, `frequency_hz`, then `d_value[<name>]` and `d_percent_nominal[<name>]` for every design variable with sensitivities. With calibration members, `converged`, `cost` and `fitted[<name>]` follow `status`, each onset target is a row (its fitted onset in the onset columns), and `onset_target_percent_nominal` and `coupled_with` follow the onset columns.'
      operationId: getStudyResults
      parameters:
      - description: A UUID as the service issued it.
        in: path
        name: id
        required: true
        schema:
          format: uuid
          type: string
      responses:
        '200':
          content:
            application/json:
              schema:
                $ref: '#/components/schemas/StudyResults'
          description: The table.
        '400':
          $ref: '#/components/responses/BadRequest'
        '401':
          $ref: '#/components/responses/Unauthorized'
        '404':
          $ref: '#/components/responses/NotFound'
        '406':
          $ref: '#/components/responses/NotAcceptable'
        '408':
          $ref: '#/components/responses/RequestTimeout'
        '413':
          $ref: '#/components/responses/PayloadTooLarge'
        '500':
          $ref: '#/components/responses/DamagedResult'
        '503':
          $ref: '#/components/responses/ServerTimeout'
      summary: Every variant's onsets and sensitivities, as JSON rows
      tags:
      - studies
  /v1/studies/{id}/results.csv:
    get:
      operationId: getStudyResultsCsv
      parameters:
      - description: A UUID as the service issued it.
        in: path
        name: id
        required: true
        schema:
          format: uuid
          type: string
      responses:
        '200':
          content:
            text/csv:
              schema:
                type: string
          description: The table of `/v1/studies/{id}/results`, header line first.
        '400':
          $ref: '#/components/responses/BadRequest'
        '401':
          $ref: '#/components/responses/Unauthorized'
        '404':
          $ref: '#/components/responses/NotFound'
        '406':
          $ref: '#/components/responses/NotAcceptable'
        '408':
          $ref: '#/components/responses/RequestTimeout'
        '413':
          $ref: '#/components/responses/PayloadTooLarge'
        '500':
          $ref: '#/components/responses/DamagedResult'
        '503':
          $ref: '#/components/responses/ServerTimeout'
      summary: Every variant's onsets and sensitivities, as CSV
      tags:
      - studies
security:
- {}
- bearerAuth: []
servers:
- description: the default of `rotorflutter serve`
  url: http://127.0.0.1:8080
tags:
- name: analyses
- name: definitions
- name: studies
- name: operation
