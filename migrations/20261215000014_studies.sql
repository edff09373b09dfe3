-- Design studies (issue 14, item 3): one request submits a set of variants of a base document,
-- each queued as an ordinary analysis.
--
-- A member names its analysis by id without a foreign key: retention and DELETE remove finished
-- analyses as they always have, and a study whose member is gone reports that member as
-- `deleted` instead of holding the analysis (and its result) forever.
CREATE TABLE studies (
    id            TEXT PRIMARY KEY,
    -- 'patches' (a list of JSON Merge Patches) or 'grid' (a cartesian grid over design variables)
    variant_form  TEXT NOT NULL CHECK (variant_form IN ('patches', 'grid')),
    -- the grid's design-variable names in axis order (a JSON array; '[]' for patches)
    axes          TEXT NOT NULL,
    member_count  BIGINT NOT NULL,
    created_at    BIGINT NOT NULL
);

CREATE TABLE study_members (
    study_id       TEXT NOT NULL REFERENCES studies (id),
    variant_index  BIGINT NOT NULL,
    analysis_id    TEXT NOT NULL,
    -- the member's variant: its merge patch, or its grid values by design-variable name (JSON)
    variant        TEXT NOT NULL,
    PRIMARY KEY (study_id, variant_index)
);

-- Client retries of POST /v1/studies: a key maps to the study its first request created.
CREATE TABLE study_idempotency_keys (
    idempotency_key  TEXT PRIMARY KEY,
    request_hash     TEXT NOT NULL,
    study_id         TEXT NOT NULL REFERENCES studies (id),
    created_at       BIGINT NOT NULL
);
