openapi: 3.1.0
info:
  title: cycletune
  version: 0.1.0
  summary: Faster cyclic robot motions that keep the motors under their temperature limit.
  description: |
    cycletune registers robot cells (a robot's dynamics and joint limits, and the thermal model of
    its motors) and their cyclic tasks (closed chains of point-to-point motions with nominal
    controller settings), then optimizes the cycle one measured cycle at a time.

    Units are SI: rad, rad/s, rad/s², N·m, kg·m², s; temperatures in °C where the field name
    ends in `_c`, temperature rises in K.

    Every error is an RFC 9457 problem (`application/problem+json`) with `type`, `title`,
    `status`, `detail` and, when one value of the request body is to blame, `field`: its path
    in the body (`robot.axes[0].inertia`, `thermal.max_temperature_c[1]`, `motions[1].start[0]`).
    A request that fails writes nothing.

    Access: every route but the public ones (health, contract, dashboard pages, login) needs a
    bearer token (`Authorization: Bearer ctk_…`, or the dashboard's cookie) with a role:
    `viewer` reads, `gateway` drives the sessions of its one cell (`next`, `cycles`) and reads
    that cell, `engineer` changes cells, tasks and sessions, `admin` also manages tokens and
    reads the audit trail. Without a token: 401; a role or cell that does not fit: 403; too
    many writes: 429 with `Retry-After`. A service listening on a loopback address in the
    default `--auth auto` mode lets requests without a token in as an engineer (not admin), when
    their `Host` names a loopback host. Writes from a browser page of another origin are 403.
  license:
    name: Apache-2.0
    identifier: Apache-2.0
servers:
  - url: http://127.0.0.1:8080
    description: A local `cycletune serve`
security:
  - bearerToken: []
  - dashboardCookie: []
tags:
  - name: cells
    description: Robot cells with their dynamic and thermal models.
  - name: tasks
    description: Cyclic tasks of a cell.
  - name: service
    description: Health and contract.
  - name: sessions
    description: Optimization sessions, one measured cycle at a time.
  - name: thermal
    description: Thermal identification and duty monitor of a cell.
  - name: profiles
    description: Stateless profile generation along a path.
  - name: dashboard
    description: Web pages for operators, served by the service itself.
  - name: access
    description: Tokens, the dashboard's login and the audit trail.
paths:
  /healthz:
    get:
      tags: [service]
      operationId: health
      security: []
      summary: Liveness and database reachability
      responses:
        "200":
          description: The service runs and its database answers.
          content:
            application/json:
              schema:
                $ref: "#/components/schemas/Health"
        "503":
          $ref: "#/components/responses/Unavailable"
  /readyz:
    get:
      tags: [service]
      operationId: ready
      security: []
      summary: Readiness, apart from liveness
      description: |
        Ready means alive, and the database's schema is the one this binary was built for:
        every migration it embeds is applied with the same contents, none failed half-way, and
        the database holds none this binary does not know. Load balancers and orchestrators
        send requests only to ready servers; `cycletune healthcheck` asks this route.
      responses:
        "200":
          description: The database answers and its schema is this version's.
          content:
            application/json:
              schema:
                $ref: "#/components/schemas/Readiness"
              example:
                status: ready
                migrations: 4
        "503":
          description: The database does not answer, or its schema is not this version's.
          content:
            application/problem+json:
              schema:
                $ref: "#/components/schemas/Problem"
              example:
                type: about:blank
                title: Service Unavailable
                status: 503
                detail: >-
                  the database schema is not the one this cycletune expects: migration 4
                  (measurement values) is not applied
  /metrics:
    get:
      tags: [service]
      operationId: metrics
      summary: Metrics in the Prometheus text format
      description: |
        Requests by route template and status with latency histograms, measurements accepted
        and refused, sessions per state, engine time per cycle, database pool connections,
        waits and errors; the README's Metrics section lists them. The Prometheus text format
        (0.0.4), or OpenMetrics text when `Accept` asks for `application/openmetrics-text`.
        Scrapers read with a viewer token; on loopback in the `auto` mode none is needed. A
        gateway token is refused: the metrics cover every cell.
      responses:
        "200":
          description: The metrics.
          content:
            text/plain:
              schema:
                type: string
              example: |
                # HELP cycletune_measurements_accepted_total Measurements posted to a session's cycles and answered 200 (a re-post of a recorded cycle counts again).
                # TYPE cycletune_measurements_accepted_total counter
                cycletune_measurements_accepted_total 42
            application/openmetrics-text:
              schema:
                type: string
        "401":
          $ref: "#/components/responses/Unauthenticated"
        "403":
          $ref: "#/components/responses/Forbidden"
        "503":
          $ref: "#/components/responses/Timeout"
  /:
    get:
      tags: [dashboard]
      operationId: dashboardCells
      security: []
      summary: Dashboard page listing every cell and its latest session
      responses:
        "200":
          description: An HTML page; its script polls the JSON routes of this service.
          content:
            text/html:
              schema:
                type: string
  /sessions/{session_id}:
    parameters:
      - name: session_id
        in: path
        required: true
        description: Key of the session shown; the page itself is the same for every key.
        schema:
          type: string
    get:
      tags: [dashboard]
      operationId: dashboardSession
      security: []
      summary: Dashboard page of one session, with convergence and profile plots
      responses:
        "200":
          description: An HTML page; its script polls the session's status, history, result and next cycle.
          content:
            text/html:
              schema:
                type: string
  /login:
    get:
      tags: [dashboard]
      operationId: dashboardLogin
      security: []
      summary: Dashboard login page
      description: |
        A form for a viewer, engineer or admin token; its script posts it to `/v1/login`, which
        keeps it in an `HttpOnly`, `SameSite=Strict` cookie, and goes back to the page the
        visitor came from (`?next=/sessions/3`).
      responses:
        "200":
          description: An HTML page.
          content:
            text/html:
              schema:
                type: string
  /dashboard/dashboard.css:
    get:
      tags: [dashboard]
      operationId: dashboardStylesheet
      security: []
      summary: Stylesheet of the dashboard pages
      responses:
        "200":
          description: CSS, embedded in the binary.
          content:
            text/css:
              schema:
                type: string
  /dashboard/dashboard.js:
    get:
      tags: [dashboard]
      operationId: dashboardScript
      security: []
      summary: Script of the dashboard pages
      responses:
        "200":
          description: JavaScript, embedded in the binary.
          content:
            text/javascript:
              schema:
                type: string
  /dashboard/assets/uplot-1.6.32.min.js:
    get:
      tags: [dashboard]
      operationId: dashboardChartScript
      security: []
      summary: Script of the charting library the dashboard's plots use (uPlot 1.6.32, MIT)
      description: |
        uPlot's published `dist/uPlot.iife.min.js`, unchanged, embedded in the binary. The path
        names the version, so the answer may be kept: `Cache-Control: public, max-age=31536000,
        immutable`.
      responses:
        "200":
          description: JavaScript, embedded in the binary.
          content:
            text/javascript:
              schema:
                type: string
  /dashboard/assets/uplot-1.6.32.min.css:
    get:
      tags: [dashboard]
      operationId: dashboardChartStylesheet
      security: []
      summary: Stylesheet of the charting library the dashboard's plots use (uPlot 1.6.32, MIT)
      description: |
        uPlot's published `dist/uPlot.min.css`, unchanged, embedded in the binary, kept as the
        script is.
      responses:
        "200":
          description: CSS, embedded in the binary.
          content:
            text/css:
              schema:
                type: string
  /v1/openapi.yaml:
    get:
      tags: [service]
      operationId: openapi
      security: []
      summary: This contract
      responses:
        "200":
          description: The OpenAPI document of this service.
          content:
            application/yaml:
              schema:
                type: object
                description: This OpenAPI 3.1 document, as YAML.
                required: [openapi, info, paths, components]
  /v1/tokens:
    get:
      tags: [access]
      operationId: listTokens
      summary: Every token, revoked ones included, never their secrets (admin)
      responses:
        "200":
          description: The tokens, oldest first.
          content:
            application/json:
              schema:
                $ref: "#/components/schemas/TokenList"
        "401":
          $ref: "#/components/responses/Unauthenticated"
        "403":
          $ref: "#/components/responses/Forbidden"
        "503":
          $ref: "#/components/responses/Timeout"
    post:
      tags: [access]
      operationId: createToken
      summary: Create a token and show its secret, this once (admin)
      description: |
        Roles: `admin` (everything, and tokens and the audit trail), `engineer` (cells, tasks,
        thermal identification, sessions), `gateway` (bound to `cell_id`: `next` and `cycles` of
        that cell's sessions, and reading that cell), `viewer` (reading). The secret is stored
        only as its SHA-256 and is not shown again. Names are unique among unrevoked tokens.
      requestBody:
        required: true
        content:
          application/json:
            schema:
              $ref: "#/components/schemas/TokenInput"
            example:
              name: control-room
              role: viewer
              expires_in_s: 7776000
      responses:
        "201":
          description: The token and its secret; `Location` gives its URL.
          headers:
            Location:
              schema:
                type: string
              example: /v1/tokens/4
          content:
            application/json:
              schema:
                $ref: "#/components/schemas/CreatedToken"
        "400":
          $ref: "#/components/responses/MalformedJson"
        "401":
          $ref: "#/components/responses/Unauthenticated"
        "403":
          $ref: "#/components/responses/Forbidden"
        "409":
          $ref: "#/components/responses/Conflict"
        "408":
          $ref: "#/components/responses/BodyTimeout"
        "413":
          $ref: "#/components/responses/PayloadTooLarge"
        "415":
          $ref: "#/components/responses/UnsupportedMediaType"
        "422":
          $ref: "#/components/responses/Invalid"
        "429":
          $ref: "#/components/responses/RateLimited"
        "503":
          $ref: "#/components/responses/Timeout"
  /v1/tokens/{token_id}:
    parameters:
      - name: token_id
        in: path
        required: true
        description: Key of the token.
        schema:
          type: integer
          format: int64
          minimum: 1
    delete:
      tags: [access]
      operationId: revokeToken
      summary: Revoke a token; it stops working at the next request (admin)
      description: The token's row stays, so that the audit trail keeps naming it. Revoking a revoked token changes nothing.
      responses:
        "200":
          description: The token, with `revoked_at`.
          content:
            application/json:
              schema:
                $ref: "#/components/schemas/Token"
        "401":
          $ref: "#/components/responses/Unauthenticated"
        "403":
          $ref: "#/components/responses/Forbidden"
        "404":
          $ref: "#/components/responses/NotFound"
        "429":
          $ref: "#/components/responses/RateLimited"
        "503":
          $ref: "#/components/responses/Timeout"
  /v1/login:
    post:
      tags: [access]
      operationId: login
      security: []
      summary: Keep a token in the dashboard's cookie
      description: |
        Checks the token and answers with `Set-Cookie: cycletune_token=…; Path=/; HttpOnly;
        SameSite=Strict` (and `Secure` behind a TLS proxy that sends `X-Forwarded-Proto:
        https`). Gateway tokens do not log in (403). Writes authenticated by the cookie need an
        `Origin` header of this service.
      requestBody:
        required: true
        content:
          application/json:
            schema:
              $ref: "#/components/schemas/LoginInput"
            example:
              token: ctk_fPq2Wl0b1tM7cVxQ9sZk3yHn8RgJdA5eUoLiT4vB6wC
      responses:
        "200":
          description: The caller; the cookie is set.
          headers:
            Set-Cookie:
              schema:
                type: string
          content:
            application/json:
              schema:
                $ref: "#/components/schemas/Me"
        "400":
          $ref: "#/components/responses/MalformedJson"
        "401":
          $ref: "#/components/responses/Unauthenticated"
        "403":
          $ref: "#/components/responses/Forbidden"
        "408":
          $ref: "#/components/responses/BodyTimeout"
        "413":
          $ref: "#/components/responses/PayloadTooLarge"
        "415":
          $ref: "#/components/responses/UnsupportedMediaType"
        "422":
          $ref: "#/components/responses/Invalid"
  /v1/logout:
    post:
      tags: [access]
      operationId: logout
      security: []
      summary: Remove the dashboard's cookie
      responses:
        "204":
          description: The cookie is removed (`Max-Age=0`).
        "403":
          $ref: "#/components/responses/Forbidden"
  /v1/me:
    get:
      tags: [access]
      operationId: me
      summary: Who the caller is
      responses:
        "200":
          description: The token's name, role and cell, or `anonymous` on loopback.
          content:
            application/json:
              schema:
                $ref: "#/components/schemas/Me"
        "401":
          $ref: "#/components/responses/Unauthenticated"
        "403":
          $ref: "#/components/responses/Forbidden"
        "503":
          $ref: "#/components/responses/Timeout"
  /v1/audit:
    get:
      tags: [access]
      operationId: audit
      summary: The audit trail of writes, newest first (admin)
      description: |
        One event per successful change (cells, tasks, applied identifications, session starts,
        pauses, resumes and cancels, tokens), naming the token that made it. Measurements are
        not repeated here: the session's history names the gateway of each
        (`GET /v1/sessions/{session_id}/history`, `measurements`).
      parameters:
        - name: actor
          in: query
          description: Only events of this token name (`anonymous` for loopback without a token).
          schema:
            type: string
        - name: method
          in: query
          description: Only this HTTP method, POST, PUT or DELETE in any case (only writes are audited).
          schema:
            type: string
            pattern: "^([Pp][Oo][Ss][Tt]|[Pp][Uu][Tt]|[Dd][Ee][Ll][Ee][Tt][Ee])$"
        - name: path
          in: query
          description: Only paths that start with this (`/v1/cells/3/`).
          schema:
            type: string
        - name: since
          in: query
          description: Only events at or after this time (RFC 3339).
          schema:
            type: string
            format: date-time
        - name: until
          in: query
          description: Only events before this time (RFC 3339).
          schema:
            type: string
            format: date-time
        - name: before
          in: query
          description: Only events older than this `audit_event_id` (the last of a page).
          schema:
            type: integer
            format: int64
            minimum: 1
        - name: limit
          in: query
          description: At most this many events.
          schema:
            type: integer
            minimum: 1
            maximum: 1000
            default: 100
      responses:
        "200":
          description: The events.
          content:
            application/json:
              schema:
                $ref: "#/components/schemas/AuditList"
        "401":
          $ref: "#/components/responses/Unauthenticated"
        "403":
          $ref: "#/components/responses/Forbidden"
        "422":
          $ref: "#/components/responses/Invalid"
        "503":
          $ref: "#/components/responses/Timeout"
  /v1/cells:
    get:
      tags: [cells]
      operationId: listCells
      summary: The cells, oldest first, a page at a time
      parameters:
        - $ref: "#/components/parameters/After"
        - $ref: "#/components/parameters/Limit"
      responses:
        "200":
          description: The cells.
          content:
            application/json:
              schema:
                $ref: "#/components/schemas/CellList"
        "422":
          $ref: "#/components/responses/Invalid"
        "401":
          $ref: "#/components/responses/Unauthenticated"
        "403":
          $ref: "#/components/responses/Forbidden"
        "503":
          $ref: "#/components/responses/Timeout"
    post:
      tags: [cells]
      operationId: createCell
      summary: Register a robot cell
      description: |
        Validates every field: finite numbers of magnitude at most 1e9, inertias and limits > 0,
        friction >= 0, position_max > position_min, thermal matrices of shape points × axes,
        and a thermal budget at every point (T_max > T_amb + gamma).
      requestBody:
        required: true
        content:
          application/json:
            schema:
              $ref: "#/components/schemas/CellInput"
            example:
              name: rx90-cell-3
              robot:
                kind: independent_axes
                axes:
                  - inertia: 6.2
                    viscous: 2.4
                    coulomb: 8.5
                    limits:
                      position_min: -2.79
                      position_max: 2.79
                      velocity: 4.1
                      acceleration: 18.0
                      torque: 260.0
              thermal:
                a: [[0.0032], [0.0006]]
                b: [[0.12], [0.9]]
                gamma: [4.0, 1.5]
                ambient_temperature_c: 25.0
                max_temperature_c: [100.0, 80.0]
      responses:
        "201":
          description: The cell is stored; `Location` gives its URL.
          headers:
            Location:
              schema:
                type: string
              example: /v1/cells/1
          content:
            application/json:
              schema:
                $ref: "#/components/schemas/Cell"
        "400":
          $ref: "#/components/responses/MalformedJson"
        "408":
          $ref: "#/components/responses/BodyTimeout"
        "413":
          $ref: "#/components/responses/PayloadTooLarge"
        "415":
          $ref: "#/components/responses/UnsupportedMediaType"
        "422":
          $ref: "#/components/responses/Invalid"
        "401":
          $ref: "#/components/responses/Unauthenticated"
        "403":
          $ref: "#/components/responses/Forbidden"
        "429":
          $ref: "#/components/responses/RateLimited"
        "503":
          $ref: "#/components/responses/Timeout"
  /v1/cells/{cell_id}:
    parameters:
      - $ref: "#/components/parameters/CellId"
    get:
      tags: [cells]
      operationId: getCell
      summary: One cell
      responses:
        "200":
          description: The cell.
          content:
            application/json:
              schema:
                $ref: "#/components/schemas/Cell"
        "404":
          $ref: "#/components/responses/NotFound"
        "401":
          $ref: "#/components/responses/Unauthenticated"
        "403":
          $ref: "#/components/responses/Forbidden"
        "503":
          $ref: "#/components/responses/Timeout"
    put:
      tags: [cells]
      operationId: replaceCell
      summary: Replace a cell
      description: |
        Replaces name, robot and thermal model at once. The new cell must still fit every task
        of the cell: a different number of axes, or a position range that no longer contains a
        task's positions, is a 409 naming the task; replace or delete those tasks first.
      requestBody:
        required: true
        content:
          application/json:
            schema:
              $ref: "#/components/schemas/CellInput"
            example:
              name: rx90-cell-3
              robot:
                kind: independent_axes
                axes:
                  - inertia: 6.2
                    viscous: 2.4
                    coulomb: 8.5
                    limits:
                      position_min: -2.79
                      position_max: 2.79
                      velocity: 4.1
                      acceleration: 18.0
                      torque: 260.0
              thermal:
                a: [[0.0035], [0.0007]]
                b: [[0.13], [0.85]]
                gamma: [4.2, 1.5]
                ambient_temperature_c: 30.0
                max_temperature_c: [100.0, 80.0]
      responses:
        "200":
          description: The cell as now stored.
          content:
            application/json:
              schema:
                $ref: "#/components/schemas/Cell"
        "400":
          $ref: "#/components/responses/MalformedJson"
        "404":
          $ref: "#/components/responses/NotFound"
        "409":
          $ref: "#/components/responses/Conflict"
        "408":
          $ref: "#/components/responses/BodyTimeout"
        "413":
          $ref: "#/components/responses/PayloadTooLarge"
        "415":
          $ref: "#/components/responses/UnsupportedMediaType"
        "422":
          $ref: "#/components/responses/Invalid"
        "401":
          $ref: "#/components/responses/Unauthenticated"
        "403":
          $ref: "#/components/responses/Forbidden"
        "429":
          $ref: "#/components/responses/RateLimited"
        "503":
          $ref: "#/components/responses/Timeout"
    delete:
      tags: [cells]
      operationId: deleteCell
      summary: Delete a cell without tasks
      description: A cell that still has tasks is not deleted (409); delete its tasks first.
      responses:
        "204":
          description: The cell is deleted.
        "404":
          $ref: "#/components/responses/NotFound"
        "409":
          $ref: "#/components/responses/Conflict"
        "401":
          $ref: "#/components/responses/Unauthenticated"
        "403":
          $ref: "#/components/responses/Forbidden"
        "429":
          $ref: "#/components/responses/RateLimited"
        "503":
          $ref: "#/components/responses/Timeout"
  /v1/cells/{cell_id}/tasks:
    parameters:
      - $ref: "#/components/parameters/CellId"
    get:
      tags: [tasks]
      operationId: listTasks
      summary: The tasks of a cell, oldest first, a page at a time
      parameters:
        - $ref: "#/components/parameters/After"
        - $ref: "#/components/parameters/Limit"
      responses:
        "200":
          description: The tasks.
          content:
            application/json:
              schema:
                $ref: "#/components/schemas/TaskList"
        "422":
          $ref: "#/components/responses/Invalid"
        "404":
          $ref: "#/components/responses/NotFound"
        "401":
          $ref: "#/components/responses/Unauthenticated"
        "403":
          $ref: "#/components/responses/Forbidden"
        "503":
          $ref: "#/components/responses/Timeout"
    post:
      tags: [tasks]
      operationId: createTask
      summary: Add a cyclic task to a cell
      description: |
        Validated against the cell: one position per axis, inside each axis' position range;
        dwell_s >= 0; nominal percentages in (0, 100]; at least two motions, each moving some
        axis; each motion starts where the previous one ends and the last one ends where the
        first one starts (within 1e-6 rad), since the cycle repeats.
      requestBody:
        required: true
        content:
          application/json:
            schema:
              $ref: "#/components/schemas/TaskInput"
            example:
              name: axis-1-sweep
              motions:
                - start: [-2.26]
                  end: [2.26]
                  dwell_s: 0.5
                  nominal:
                    acceleration_pct: 80.0
                    velocity_pct: 100.0
                    deceleration_pct: 80.0
                - start: [2.26]
                  end: [-2.26]
                  dwell_s: 0.5
                  nominal:
                    acceleration_pct: 80.0
                    velocity_pct: 100.0
                    deceleration_pct: 80.0
      responses:
        "201":
          description: The task is stored; `Location` gives its URL.
          headers:
            Location:
              schema:
                type: string
              example: /v1/cells/1/tasks/1
          content:
            application/json:
              schema:
                $ref: "#/components/schemas/Task"
        "400":
          $ref: "#/components/responses/MalformedJson"
        "404":
          $ref: "#/components/responses/NotFound"
        "408":
          $ref: "#/components/responses/BodyTimeout"
        "413":
          $ref: "#/components/responses/PayloadTooLarge"
        "415":
          $ref: "#/components/responses/UnsupportedMediaType"
        "422":
          $ref: "#/components/responses/Invalid"
        "401":
          $ref: "#/components/responses/Unauthenticated"
        "403":
          $ref: "#/components/responses/Forbidden"
        "429":
          $ref: "#/components/responses/RateLimited"
        "503":
          $ref: "#/components/responses/Timeout"
  /v1/cells/{cell_id}/tasks/{task_id}:
    parameters:
      - $ref: "#/components/parameters/CellId"
      - $ref: "#/components/parameters/TaskId"
    get:
      tags: [tasks]
      operationId: getTask
      summary: One task of a cell
      responses:
        "200":
          description: The task.
          content:
            application/json:
              schema:
                $ref: "#/components/schemas/Task"
        "404":
          $ref: "#/components/responses/NotFound"
        "401":
          $ref: "#/components/responses/Unauthenticated"
        "403":
          $ref: "#/components/responses/Forbidden"
        "503":
          $ref: "#/components/responses/Timeout"
    put:
      tags: [tasks]
      operationId: replaceTask
      summary: Replace a task
      description: Replaces name and motions at once; validated against the cell as on creation.
      requestBody:
        required: true
        content:
          application/json:
            schema:
              $ref: "#/components/schemas/TaskInput"
            example:
              name: axis-1-sweep
              motions:
                - start: [-2.26]
                  end: [2.26]
                  dwell_s: 0.5
                  nominal:
                    acceleration_pct: 100.0
                    velocity_pct: 100.0
                    deceleration_pct: 100.0
                - start: [2.26]
                  end: [-2.26]
                  dwell_s: 0.8
                  nominal:
                    acceleration_pct: 100.0
                    velocity_pct: 100.0
                    deceleration_pct: 100.0
      responses:
        "200":
          description: The task as now stored.
          content:
            application/json:
              schema:
                $ref: "#/components/schemas/Task"
        "400":
          $ref: "#/components/responses/MalformedJson"
        "404":
          $ref: "#/components/responses/NotFound"
        "408":
          $ref: "#/components/responses/BodyTimeout"
        "413":
          $ref: "#/components/responses/PayloadTooLarge"
        "415":
          $ref: "#/components/responses/UnsupportedMediaType"
        "422":
          $ref: "#/components/responses/Invalid"
        "401":
          $ref: "#/components/responses/Unauthenticated"
        "403":
          $ref: "#/components/responses/Forbidden"
        "429":
          $ref: "#/components/responses/RateLimited"
        "503":
          $ref: "#/components/responses/Timeout"
    delete:
      tags: [tasks]
      operationId: deleteTask
      summary: Delete a task without optimization sessions
      description: |
        A task with optimization sessions is kept (409): their measurements refer to it. The
        detail lists the sessions.
      responses:
        "204":
          description: The task is deleted.
        "404":
          $ref: "#/components/responses/NotFound"
        "409":
          $ref: "#/components/responses/Conflict"
        "401":
          $ref: "#/components/responses/Unauthenticated"
        "403":
          $ref: "#/components/responses/Forbidden"
        "429":
          $ref: "#/components/responses/RateLimited"
        "503":
          $ref: "#/components/responses/Timeout"
  # Thermal identification and prediction (issue 3), profiles (issue 4).
  /v1/cells/{cell_id}/thermal-identification:
    parameters:
      - $ref: "#/components/parameters/CellId"
    post:
      tags: [thermal]
      operationId: identifyThermalModel
      summary: Fit the cell's thermal model to calibration runs
      description: |
        Least squares of eq. (1) over the runs, per point j: ΔT_rj = Σ_k A_jk·I_rk + B_jk·V_rk + γ_j
        with ΔT_rj = stabilized − ambient temperature of run r. Returns A, B, γ with Student-t
        intervals at `confidence`, the mean relative prediction error, and a warning for every
        interval containing zero. Needs at least 2·axes + 2 runs whose mean squares of torque and
        velocity vary independently; fewer, or dependent runs, are a 422 saying how many are
        needed. With `apply=true` the fitted A, B, γ replace the cell's (ambient and maximum
        temperatures kept) in the same transaction; otherwise nothing is written.
      parameters:
        - name: apply
          in: query
          required: false
          description: Store the fitted model on the cell.
          schema:
            type: boolean
            default: false
      requestBody:
        required: true
        content:
          application/json:
            schema:
              $ref: "#/components/schemas/IdentificationRequest"
            example:
              confidence: 0.95
              runs:
                - {mean_sq_torque: [420.0], mean_sq_velocity: [2.1], ambient_temperature_c: 22.5, stabilized_temperature_c: [28.1, 26.0]}
                - {mean_sq_torque: [1850.0], mean_sq_velocity: [3.4], ambient_temperature_c: 23.0, stabilized_temperature_c: [33.2, 28.6]}
                - {mean_sq_torque: [960.0], mean_sq_velocity: [8.8], ambient_temperature_c: 24.1, stabilized_temperature_c: [32.6, 33.4]}
                - {mean_sq_torque: [2400.0], mean_sq_velocity: [6.5], ambient_temperature_c: 25.2, stabilized_temperature_c: [37.3, 34.0]}
                - {mean_sq_torque: [610.0], mean_sq_velocity: [11.2], ambient_temperature_c: 21.8, stabilized_temperature_c: [29.4, 33.0]}
                - {mean_sq_torque: [1500.0], mean_sq_velocity: [1.2], ambient_temperature_c: 26.0, stabilized_temperature_c: [35.2, 29.5]}
                - {mean_sq_torque: [2100.0], mean_sq_velocity: [10.1], ambient_temperature_c: 24.7, stabilized_temperature_c: [36.9, 36.1]}
                - {mean_sq_torque: [1200.0], mean_sq_velocity: [5.6], ambient_temperature_c: 22.9, stabilized_temperature_c: [31.6, 29.7]}
                - {mean_sq_torque: [300.0], mean_sq_velocity: [4.0], ambient_temperature_c: 25.5, stabilized_temperature_c: [31.3, 30.7]}
                - {mean_sq_torque: [1700.0], mean_sq_velocity: [7.7], ambient_temperature_c: 23.6, stabilized_temperature_c: [34.1, 32.9]}
      responses:
        "200":
          description: The fit, and the thermal model it gives the cell.
          content:
            application/json:
              schema:
                $ref: "#/components/schemas/Identification"
        "400":
          $ref: "#/components/responses/MalformedJson"
        "404":
          $ref: "#/components/responses/NotFound"
        "408":
          $ref: "#/components/responses/BodyTimeout"
        "413":
          $ref: "#/components/responses/PayloadTooLarge"
        "415":
          $ref: "#/components/responses/UnsupportedMediaType"
        "422":
          $ref: "#/components/responses/Invalid"
        "401":
          $ref: "#/components/responses/Unauthenticated"
        "403":
          $ref: "#/components/responses/Forbidden"
        "429":
          $ref: "#/components/responses/RateLimited"
        "503":
          $ref: "#/components/responses/Timeout"
  /v1/cells/{cell_id}/thermal-prediction:
    parameters:
      - $ref: "#/components/parameters/CellId"
    post:
      tags: [thermal]
      operationId: predictTemperatures
      summary: Stabilized temperatures of a cycle repeated forever (duty monitor)
      description: |
        From a cycle's measured traces (shared timestamps, increasing, not necessarily uniform;
        torque and velocity per axis) or its mean squares, eq. (1) of the cell's thermal model
        gives the stabilized temperature of each point, the margin T_max − T [K], and, when the
        cycle time is known, the constraint of eq. (7), −margin·t_c [K·s] (≤ 0 is admissible).
        Give `trace` or `mean_squares`, not both.

        A trace is read as samples of signals that are linear between samples; the default
        quadrature, `linear_interpolant`, integrates their squares exactly on any spacing and is
        never negative. `simpson` is accepted for evenly spaced timestamps only (every step within
        1e-6 of the mean step), a 422 on `quadrature` otherwise. Plausible magnitudes, a 422
        naming the field outside them: trace span and `duration` ≤ 1e6 s, |torque| ≤ 1e6 N·m,
        |velocity| ≤ 1e6 rad/s, mean squares ≤ 1e12 (N²·m² or rad²/s²).
      requestBody:
        required: true
        content:
          application/json:
            schema:
              $ref: "#/components/schemas/PredictionRequest"
            example:
              trace:
                timestamps: [0.0, 0.2, 0.45, 0.7, 0.9, 1.1, 1.36, 1.6, 1.8, 2.0]
                torque: [[95.0, 60.0, 22.0, 18.0, 15.0, -70.0, -110.0, -40.0, -20.0, 0.0]]
                velocity: [[0.0, 1.8, 3.4, 3.9, 4.0, 3.6, 2.1, 0.9, 0.3, 0.0]]
              quadrature: linear_interpolant
      responses:
        "200":
          description: Temperatures, margins and the limiting point.
          content:
            application/json:
              schema:
                $ref: "#/components/schemas/Prediction"
        "400":
          $ref: "#/components/responses/MalformedJson"
        "404":
          $ref: "#/components/responses/NotFound"
        "415":
          $ref: "#/components/responses/UnsupportedMediaType"
        "422":
          $ref: "#/components/responses/Invalid"
        "401":
          $ref: "#/components/responses/Unauthenticated"
        "403":
          $ref: "#/components/responses/Forbidden"
        "429":
          $ref: "#/components/responses/RateLimited"
        "503":
          $ref: "#/components/responses/Timeout"
        "408":
          $ref: "#/components/responses/BodyTimeout"
        "413":
          $ref: "#/components/responses/PayloadTooLarge"
  /v1/profiles:
    post:
      tags: [profiles]
      operationId: generateProfile
      summary: Generate one profile along one path (stateless)
      description: |
        The robot and thermal model of a stored cell (`cell_id`) or inline (`robot`, `thermal`);
        one motion (`start` and `end`, or `waypoints` of a C² spline path); a generator:
        `bang_zero_bang` (limits `path`, `joint` or `percent` of the joint limits), `analytic`
        (single axis, §4.1.2), `spline` (§4.2, at most 64 knots and 500 SQP iterations) or
        `convex` (time optimal on a grid of at most 2000 points, at most 200 convex programs);
        the budget p of problem (6) [K·s]: ∫(AΓ² + Bq̇²)dt − (T_max − γ − T_amb)·t_f ≤ p, with
        p = 0 the motion alone, repeated, reaches T_max. Samples every `sample_period` [s], at
        most 20000. A budget no motion meets is a 422 on `budget` naming the limiting point and,
        where one exists, the smallest feasible budget. The cell's joint velocity, acceleration
        and torque limits are enforced unless `joint_limits` is `ignore`: the spline and convex
        generators optimize under them (the binding one is `active_limit`); BANG-zero-BANG limits or an analytic
        optimum over one are a 422 on `joint_limits` with the member `limit` (joint, quantity,
        exact peak, limit, time). Peaks are maxima of the law, Coulomb friction included at
        t = 0⁺ and t_f⁻; `joint_limits.exceeded` lists every limit the profile exceeds.
      requestBody:
        required: true
        content:
          application/json:
            schema:
              $ref: "#/components/schemas/ProfileRequest"
            example:
              robot: {kind: builtin, model: rx90_axis1}
              thermal:
                a: [[0.04]]
                b: [[0.3]]
                gamma: [2.0]
                ambient_temperature_c: 25.0
                max_temperature_c: [70.0]
              motion: {start: [-2.26], end: [2.26]}
              generator: {kind: spline, settings: {knots: 32}}
              budget: 0.0
              sample_period: 0.01
      responses:
        "200":
          description: The verified profile with its samples and thermal evaluation.
          content:
            application/json:
              schema:
                $ref: "#/components/schemas/Profile"
        "400":
          $ref: "#/components/responses/MalformedJson"
        "408":
          $ref: "#/components/responses/BodyTimeout"
        "413":
          $ref: "#/components/responses/PayloadTooLarge"
        "415":
          $ref: "#/components/responses/UnsupportedMediaType"
        "422":
          $ref: "#/components/responses/Invalid"
        "401":
          $ref: "#/components/responses/Unauthenticated"
        "403":
          $ref: "#/components/responses/Forbidden"
        "429":
          $ref: "#/components/responses/RateLimited"
        "503":
          $ref: "#/components/responses/Timeout"
  # Optimization sessions (issue 6).
  /v1/cells/{cell_id}/sessions:
    parameters:
      - $ref: "#/components/parameters/CellId"
    post:
      tags: [sessions]
      operationId: startSession
      summary: Start an optimization session for a task of the cell
      description: |
        Freezes the cell and the task as they are now (later edits do not reach the session)
        and proposes the nominal cycle first. The parameters are the acceleration, velocity and
        deceleration of each motion as multiples of their nominal values (`bang_zero_bang`), or
        the thermal budget of each motion (`spline`, the complete two-level algorithm). Omitted
        settings take their defaults, shown in the answer's `spec`. A cell runs one active
        (running or paused) session at a time: a second start is a 409 naming the first.
      requestBody:
        required: true
        content:
          application/json:
            schema:
              $ref: "#/components/schemas/SessionStart"
            example:
              task_id: 1
              generator:
                kind: bang_zero_bang
                min_scale: 0.1
                max_scale: 1.5
              penalty:
                method: augmented_lagrangian
              stop:
                max_cycles: 200
                rho_end: 0.01
                cycle_time_noise_s: 0.002
              cycles_per_evaluation: 1
              sample_period_s: 0.004
              safety:
                confidence: 0.99
                confirmations: 3
      responses:
        "201":
          description: The session runs; `Location` gives its URL. Its first cycle is pending.
          headers:
            Location:
              schema:
                type: string
              example: /v1/sessions/1
          content:
            application/json:
              schema:
                $ref: "#/components/schemas/Session"
        "400":
          $ref: "#/components/responses/MalformedJson"
        "404":
          $ref: "#/components/responses/NotFound"
        "409":
          $ref: "#/components/responses/Conflict"
        "408":
          $ref: "#/components/responses/BodyTimeout"
        "413":
          $ref: "#/components/responses/PayloadTooLarge"
        "415":
          $ref: "#/components/responses/UnsupportedMediaType"
        "422":
          $ref: "#/components/responses/Invalid"
        "401":
          $ref: "#/components/responses/Unauthenticated"
        "403":
          $ref: "#/components/responses/Forbidden"
        "429":
          $ref: "#/components/responses/RateLimited"
        "503":
          $ref: "#/components/responses/Timeout"
  /v1/sessions:
    get:
      tags: [sessions]
      operationId: listSessions
      summary: Sessions, oldest first, a page at a time
      description: |
        Filtered by cell, state and cell name. The answer carries an `ETag`; sent back in
        `If-None-Match`, it is answered 304 without a body while the page is unchanged.
      parameters:
        - $ref: "#/components/parameters/After"
        - $ref: "#/components/parameters/Limit"
        - name: cell
          in: query
          required: false
          description: Only the sessions of this cell.
          schema:
            type: integer
            format: int64
            minimum: 1
        - name: state
          in: query
          required: false
          description: Only the sessions in this state.
          schema:
            $ref: "#/components/schemas/SessionState"
        - name: q
          in: query
          required: false
          description: Only the sessions of cells whose name contains this text, ignoring ASCII case.
          schema:
            type: string
            maxLength: 200
        - $ref: "#/components/parameters/IfNoneMatch"
      responses:
        "200":
          description: The sessions.
          headers:
            ETag:
              $ref: "#/components/headers/ETag"
          content:
            application/json:
              schema:
                $ref: "#/components/schemas/SessionList"
        "304":
          $ref: "#/components/responses/NotModified"
        "422":
          $ref: "#/components/responses/Invalid"
        "401":
          $ref: "#/components/responses/Unauthenticated"
        "403":
          $ref: "#/components/responses/Forbidden"
        "503":
          $ref: "#/components/responses/Timeout"
  /v1/fleet:
    get:
      tags: [sessions]
      operationId: fleet
      summary: The cells with their latest session, a page at a time, for fleet dashboards
      description: |
        One row per cell: its key, its name and its latest session as
        `GET /v1/sessions/{session_id}` returns it (the active one when the cell has one), or
        null before its first session. Filtered by the state of the latest session, by cell
        and by name; in key order, or sorted across the whole filtered fleet by `sort` before
        paging (ties by cell key); a page at a time (`after` is the `next_after` of the page
        before). Every page carries `summary`, the alert counts of every cell that passes the
        filters, not only of the page. The answer carries an `ETag`; sent back in
        `If-None-Match`, it is answered 304 without a body while the page is unchanged, so
        that polling an unchanged fleet moves no data.
      parameters:
        - name: after
          in: query
          required: false
          description: |
            Where the page starts: the `next_after` of the page before. In key order (no
            `sort`) it is the last cell key of the page before, a whole number (0 from the
            start). Under a `sort` it is an opaque cursor holding that sort, the last cell's
            sort key and its cell key, so that a walk through the pages neither skips nor
            repeats a cell while nothing changes, even when that cell is deleted meanwhile; a
            cursor of another sort, or a cell key under a sort, is refused (422 naming
            `after`).
          schema:
            type: string
            maxLength: 4000
          example: 5b22616c65727473222c7b22416c65727473223a5b302c302c2243656c6c2d303437225d7d2c34375d
        - $ref: "#/components/parameters/Limit"
        - name: sort
          in: query
          required: false
          description: |
            Sorts the whole filtered fleet before paging, with the keys and meanings of the
            dashboard's cells page; ties by cell key; without it, in cell key order.
            `alerts`: most alerts first (over limit, failed, stalled gateway), then the worst
            thermal state (over, near, ok), then name (case-sensitive); `name`: name, ignoring
            case; `state`: state of the latest session by name, cells without one last; `gain`:
            highest gain first, cells without one last; `margin`: smallest temperature margin
            (share of a point's headroom left) first, cells without one last. Any other value
            is refused (422 naming `sort`).
          schema:
            type: string
            enum: [alerts, name, state, gain, margin]
          example: alerts
        - name: cell
          in: query
          required: false
          description: Only this cell.
          schema:
            type: integer
            format: int64
            minimum: 1
        - name: state
          in: query
          required: false
          description: Only the cells whose latest session is in this state.
          schema:
            $ref: "#/components/schemas/SessionState"
        - name: q
          in: query
          required: false
          description: Only the cells whose name contains this text, ignoring ASCII case.
          schema:
            type: string
            maxLength: 200
        - $ref: "#/components/parameters/IfNoneMatch"
      responses:
        "200":
          description: The fleet.
          headers:
            ETag:
              $ref: "#/components/headers/ETag"
          content:
            application/json:
              schema:
                $ref: "#/components/schemas/Fleet"
        "304":
          $ref: "#/components/responses/NotModified"
        "422":
          $ref: "#/components/responses/Invalid"
        "401":
          $ref: "#/components/responses/Unauthenticated"
        "403":
          $ref: "#/components/responses/Forbidden"
        "503":
          $ref: "#/components/responses/Timeout"
  /v1/sessions/{session_id}:
    parameters:
      - $ref: "#/components/parameters/SessionId"
    get:
      tags: [sessions]
      operationId: getSession
      summary: Status of a session
      description: |
        State, cycles used, current and best cycle time, constraint values and predicted
        stabilized temperature per point, multipliers and penalties of the optimizer.
      responses:
        "200":
          description: The session.
          content:
            application/json:
              schema:
                $ref: "#/components/schemas/Session"
        "404":
          $ref: "#/components/responses/NotFound"
        "401":
          $ref: "#/components/responses/Unauthenticated"
        "403":
          $ref: "#/components/responses/Forbidden"
        "503":
          $ref: "#/components/responses/Timeout"
  /v1/sessions/{session_id}/next:
    parameters:
      - $ref: "#/components/parameters/SessionId"
    get:
      tags: [sessions]
      operationId: nextCycle
      summary: The cycle the cell must run next
      description: |
        The PLC gateway's loop: get the next cycle, run it, post its measurement to `cycles`.
        The same cycle is answered until its measurement is accepted; a restarted service
        answers the very same cycle. 204 once the session has ended. While the session is
        paused the answer is a 409, after waiting up to `wait_s` for it to be resumed.
      parameters:
        - name: wait_s
          in: query
          required: false
          description: |
            While the session is paused, wait up to this long for a resume [s]; at most the
            request timeout (`--request-timeout`) less 2 s. Default 0.
          schema:
            type: number
            minimum: 0
        - name: sample_period_s
          in: query
          required: false
          description: |
            Add to every motion, whatever its law, its joint positions and velocities at this
            period (`samples`) [s], for a gateway that streams set points instead of typing
            the BANG-zero-BANG percentages into the controller. In [0.0001, 1]; at most
            100 000 instants per answer.
          schema:
            type: number
            minimum: 0.0001
            maximum: 1
      responses:
        "200":
          description: The cycle to run.
          content:
            application/json:
              schema:
                $ref: "#/components/schemas/CycleRequest"
        "204":
          description: The session has ended; there is no cycle to run.
        "404":
          $ref: "#/components/responses/NotFound"
        "409":
          $ref: "#/components/responses/Conflict"
        "422":
          $ref: "#/components/responses/Invalid"
        "401":
          $ref: "#/components/responses/Unauthenticated"
        "403":
          $ref: "#/components/responses/Forbidden"
        "503":
          $ref: "#/components/responses/Timeout"
  /v1/sessions/{session_id}/cycles:
    parameters:
      - $ref: "#/components/parameters/SessionId"
    post:
      tags: [sessions]
      operationId: postMeasurement
      summary: The measurement of the pending cycle
      description: |
        What the cell measured while running the pending cycle: its cycle time and either raw
        traces (timestamps, torque and velocity per axis) or the mean squares per axis. The
        service computes the cycle time and the thermal constraint from the measurement, never
        from the model, and moves the optimizer. The body is stored as posted.

        Idempotent: posting cycle k again with the same values answers the same outcome and
        stores nothing; other values for a recorded cycle are a 409. A post for another cycle
        than the pending one is a 409 naming the pending cycle. An invalid measurement
        (non-finite, wrong axis count, traces of unequal length, non-increasing timestamps,
        traces not covering the cycle time, non-positive cycle time) is a 422 naming the field,
        and nothing is stored. A paused session still takes the measurement of the cycle it had
        handed out; an ended or cancelled one takes none.
      requestBody:
        required: true
        content:
          application/json:
            schema:
              $ref: "#/components/schemas/Measurement"
            example:
              status: completed
              cycle: 1
              cycle_time_s: 4.12
              duty:
                kind: mean_squares
                mean_sq_torque: [2386.4]
                mean_sq_velocity: [8.21]
      responses:
        "200":
          description: The measurement is recorded (or was already, with the same values).
          content:
            application/json:
              schema:
                $ref: "#/components/schemas/MeasurementOutcome"
        "400":
          $ref: "#/components/responses/MalformedJson"
        "404":
          $ref: "#/components/responses/NotFound"
        "409":
          $ref: "#/components/responses/Conflict"
        "408":
          $ref: "#/components/responses/BodyTimeout"
        "413":
          $ref: "#/components/responses/PayloadTooLarge"
        "415":
          $ref: "#/components/responses/UnsupportedMediaType"
        "422":
          $ref: "#/components/responses/Invalid"
        "401":
          $ref: "#/components/responses/Unauthenticated"
        "403":
          $ref: "#/components/responses/Forbidden"
        "429":
          $ref: "#/components/responses/RateLimited"
        "503":
          $ref: "#/components/responses/Timeout"
  /v1/sessions/{session_id}/history:
    parameters:
      - $ref: "#/components/parameters/SessionId"
    get:
      tags: [sessions]
      operationId: sessionHistory
      summary: One row per evaluation, for plots
      responses:
        "200":
          description: The evaluations, in order.
          content:
            application/json:
              schema:
                $ref: "#/components/schemas/SessionHistory"
        "404":
          $ref: "#/components/responses/NotFound"
        "401":
          $ref: "#/components/responses/Unauthenticated"
        "403":
          $ref: "#/components/responses/Forbidden"
        "503":
          $ref: "#/components/responses/Timeout"
  /v1/sessions/{session_id}/result:
    parameters:
      - $ref: "#/components/parameters/SessionId"
    get:
      tags: [sessions]
      operationId: sessionResult
      summary: The best feasible cycle and its gain over nominal
      description: |
        The fastest evaluation measured within every temperature limit, with its motions ready
        to deploy; final once the session has ended (`is_final`). 404 until a cycle has been
        measured within the limits.
      responses:
        "200":
          description: The best feasible cycle so far.
          content:
            application/json:
              schema:
                $ref: "#/components/schemas/SessionResult"
        "404":
          $ref: "#/components/responses/NotFound"
        "401":
          $ref: "#/components/responses/Unauthenticated"
        "403":
          $ref: "#/components/responses/Forbidden"
        "503":
          $ref: "#/components/responses/Timeout"
  /v1/sessions/{session_id}/profiles:
    parameters:
      - $ref: "#/components/parameters/SessionId"
    get:
      tags: [sessions]
      operationId: sessionProfiles
      summary: Joint velocity and torque profiles of the current and the best cycle
      description: |
        Samples every motion of the pending cycle (`current`, null once the session has ended)
        and of the best cycle measured within the temperature limits (`best`, null before any)
        through the cell frozen at the session's start: joint velocities q̇ = Q'·λ̇ and torques Γ
        of eq. (37) of the report (inertia, Coriolis and centrifugal, friction, gravity), against
        time from the start of each motion. `samples` instants are spread evenly over each motion,
        plus both sides of every breakpoint of its time law, so torque steps plot as steps; the
        first and last samples are the robot at rest. The joint limits come along for drawing.
      parameters:
        - name: samples
          in: query
          required: false
          description: |
            Evenly spread samples per motion, ends included. Default 101. At most 50 000 over
            all the motions of a cycle (500 per motion for a task of 100): more is a 422 on
            `samples` that names the most this task allows.
          schema:
            type: integer
            minimum: 2
            maximum: 2001
      responses:
        "200":
          description: The profiles.
          content:
            application/json:
              schema:
                $ref: "#/components/schemas/SessionProfiles"
        "404":
          $ref: "#/components/responses/NotFound"
        "422":
          $ref: "#/components/responses/Invalid"
        "401":
          $ref: "#/components/responses/Unauthenticated"
        "403":
          $ref: "#/components/responses/Forbidden"
        "503":
          $ref: "#/components/responses/Timeout"
  /v1/sessions/{session_id}/events:
    parameters:
      - $ref: "#/components/parameters/SessionId"
    get:
      tags: [sessions]
      operationId: sessionEvents
      summary: Follow a session as server-sent events
      description: |
        A `text/event-stream` that opens with the session as `GET /v1/sessions/{session_id}`
        returns it, and sends it again after every change: each accepted measurement, each
        pause, resume or cancel. Events are named `session`; their `id` is
        `{cycles_used}:{state}`; their `data` is the Session as JSON. Changes in quick succession
        may come as one event with the latest state. The stream ends after the event of an ended
        session (converged, stopped, failed or cancelled); an ended session sends that one event.
        A comment is sent every 15 s while nothing happens, and a shutdown of the service ends
        every stream (clients reconnect). Dashboards refresh on each event instead of polling.
      responses:
        "200":
          description: The event stream.
          content:
            text/event-stream:
              schema:
                type: object
                description: One event of the stream.
                required: [event, id, data]
                properties:
                  event:
                    type: string
                    const: session
                  id:
                    type: string
                    description: "`{cycles_used}:{state}`."
                  data:
                    type: string
                    contentMediaType: application/json
                    contentSchema:
                      $ref: "#/components/schemas/Session"
              example: |
                event: session
                id: 3:running
                data: {"session_id":1,"cell_id":1,"task_id":1,"state":"running",...}
        "401":
          $ref: "#/components/responses/Unauthenticated"
        "403":
          $ref: "#/components/responses/Forbidden"

        "404":
          $ref: "#/components/responses/NotFound"
        "503":
          $ref: "#/components/responses/Timeout"
  /v1/sessions/{session_id}/pause:
    parameters:
      - $ref: "#/components/parameters/SessionId"
    post:
      tags: [sessions]
      operationId: pauseSession
      summary: Hand out no new cycle until resumed
      description: Pausing a paused session changes nothing; an ended session is a 409.
      responses:
        "200":
          description: The session, paused.
          content:
            application/json:
              schema:
                $ref: "#/components/schemas/Session"
        "404":
          $ref: "#/components/responses/NotFound"
        "409":
          $ref: "#/components/responses/Conflict"
        "401":
          $ref: "#/components/responses/Unauthenticated"
        "403":
          $ref: "#/components/responses/Forbidden"
        "429":
          $ref: "#/components/responses/RateLimited"
        "503":
          $ref: "#/components/responses/Timeout"
  /v1/sessions/{session_id}/resume:
    parameters:
      - $ref: "#/components/parameters/SessionId"
    post:
      tags: [sessions]
      operationId: resumeSession
      summary: Hand out cycles again
      description: Resuming a running session changes nothing; an ended session is a 409.
      responses:
        "200":
          description: The session, running.
          content:
            application/json:
              schema:
                $ref: "#/components/schemas/Session"
        "404":
          $ref: "#/components/responses/NotFound"
        "409":
          $ref: "#/components/responses/Conflict"
        "401":
          $ref: "#/components/responses/Unauthenticated"
        "403":
          $ref: "#/components/responses/Forbidden"
        "429":
          $ref: "#/components/responses/RateLimited"
        "503":
          $ref: "#/components/responses/Timeout"
  /v1/sessions/{session_id}/cancel:
    parameters:
      - $ref: "#/components/parameters/SessionId"
    post:
      tags: [sessions]
      operationId: cancelSession
      summary: End the session now
      description: |
        The best feasible cycle measured so far becomes the final result; the cell is free for
        a new session. Cancelling a cancelled session changes nothing; a session that ended
        otherwise is a 409.
      responses:
        "200":
          description: The session, cancelled.
          content:
            application/json:
              schema:
                $ref: "#/components/schemas/Session"
        "404":
          $ref: "#/components/responses/NotFound"
        "409":
          $ref: "#/components/responses/Conflict"
        "401":
          $ref: "#/components/responses/Unauthenticated"
        "403":
          $ref: "#/components/responses/Forbidden"
        "429":
          $ref: "#/components/responses/RateLimited"
        "503":
          $ref: "#/components/responses/Timeout"
components:
  parameters:
    IfNoneMatch:
      name: If-None-Match
      in: header
      required: false
      description: The `ETag` of an earlier answer; 304 without a body while it still matches.
      schema:
        type: string
    After:
      name: after
      in: query
      required: false
      description: Only the rows whose key is above this one (the last key of the page before); 0 from the start.
      schema:
        type: integer
        format: int64
        minimum: 0
        default: 0
    Limit:
      name: limit
      in: query
      required: false
      description: At most this many rows; the next page starts after the last key of this one.
      schema:
        type: integer
        minimum: 1
        maximum: 1000
        default: 100
    CellId:
      name: cell_id
      in: path
      required: true
      description: Key of the cell, as returned on creation.
      schema:
        type: integer
        format: int64
        minimum: 1
    TaskId:
      name: task_id
      in: path
      required: true
      description: Key of the task, as returned on creation.
      schema:
        type: integer
        format: int64
        minimum: 1
    SessionId:
      name: session_id
      in: path
      required: true
      description: Key of the session, as returned on its start.
      schema:
        type: integer
        format: int64
        minimum: 1
  securitySchemes:
    bearerToken:
      type: http
      scheme: bearer
      description: A token created by `cycletune token create` or `POST /v1/tokens` (`ctk_…`).
    dashboardCookie:
      type: apiKey
      in: cookie
      name: cycletune_token
      description: The same token, kept by the dashboard's login (`POST /v1/login`).
  headers:
    ETag:
      description: A digest of the answer's bytes; send it back in `If-None-Match`.
      schema:
        type: string
      example: '"1c4-8f0c2e4d9a1b3c57"'
  responses:
    NotModified:
      description: The answer is unchanged since the `ETag` sent in `If-None-Match`; no body.
      headers:
        ETag:
          $ref: "#/components/headers/ETag"
    Unauthenticated:
      description: |
        No token where one is needed, or an unknown, revoked or expired one (never echoed).
      headers:
        WWW-Authenticate:
          schema:
            type: string
          example: Bearer realm="cycletune"
      content:
        application/problem+json:
          schema:
            $ref: "#/components/schemas/Problem"
          example:
            type: urn:cycletune:problem:unauthenticated
            title: Unauthorized
            status: 401
            detail: "this route needs a token: send `Authorization: Bearer <token>`"
    Forbidden:
      description: |
        The token's role may not do this, a gateway token names another cell, or a browser
        write comes from another origin.
      content:
        application/problem+json:
          schema:
            $ref: "#/components/schemas/Problem"
          example:
            type: urn:cycletune:problem:forbidden
            title: Forbidden
            status: 403
            detail: the gateway token "plc-line-2" drives cell 3 only
    RateLimited:
      description: The token made more writes than its rate (`--write-rate`, `--write-burst`).
      headers:
        Retry-After:
          description: Seconds until the next write is accepted.
          schema:
            type: integer
      content:
        application/problem+json:
          schema:
            $ref: "#/components/schemas/Problem"
          example:
            type: urn:cycletune:problem:rate-limited
            title: Too Many Requests
            status: 429
            detail: "the token \"plc-line-2\" made more than 20 writes per second; retry in 1 s"
    MalformedJson:
      description: The body is not valid JSON.
      content:
        application/problem+json:
          schema:
            $ref: "#/components/schemas/Problem"
    NotFound:
      description: No such cell, task or route.
      content:
        application/problem+json:
          schema:
            $ref: "#/components/schemas/Problem"
          example:
            type: urn:cycletune:problem:not-found
            title: Not Found
            status: 404
            detail: no cell 42
    Conflict:
      description: The request contradicts what is stored; `detail` says how to resolve it.
      content:
        application/problem+json:
          schema:
            $ref: "#/components/schemas/Problem"
          example:
            type: urn:cycletune:problem:conflict
            title: Conflict
            status: 409
            detail: "cell 1 still has 1 task(s) (1); delete them first"
    BodyTimeout:
      description: The body did not arrive within `--body-timeout` (default 20 s).
      content:
        application/problem+json:
          schema:
            $ref: "#/components/schemas/Problem"
    PayloadTooLarge:
      description: The body exceeds the size limit (`--body-limit`, default 1 MiB).
      content:
        application/problem+json:
          schema:
            $ref: "#/components/schemas/Problem"
    UnsupportedMediaType:
      description: The body is not declared as `application/json`.
      content:
        application/problem+json:
          schema:
            $ref: "#/components/schemas/Problem"
    Invalid:
      description: A value is missing, of the wrong type or invalid; `field` names it.
      content:
        application/problem+json:
          schema:
            $ref: "#/components/schemas/Problem"
          example:
            type: urn:cycletune:problem:validation
            title: Invalid request body
            status: 422
            detail: "thermal.max_temperature_c[0]: empty thermal budget: T_max 28 <= T_amb 25 + gamma 4, the robot cannot move at all"
            field: thermal.max_temperature_c[0]
    Unavailable:
      description: The database does not answer.
      content:
        application/problem+json:
          schema:
            $ref: "#/components/schemas/Problem"
    Timeout:
      description: |
        The request took longer than the request timeout (`--request-timeout`, default 30 s)
        and was cut off; a write that had not committed by then is rolled back. With several
        replicas on one PostgreSQL database, also a write that other replicas kept writing the
        same session under (three tries from their state): nothing was stored; send it again.
      content:
        application/problem+json:
          schema:
            $ref: "#/components/schemas/Problem"
  schemas:
    Role:
      type: string
      enum: [admin, engineer, gateway, viewer]
    Token:
      type: object
      required: [token_id, name, role, cell_id, created_by, created_at, expires_at, revoked_at]
      properties:
        token_id:
          type: integer
          format: int64
        name:
          type: string
        role:
          $ref: "#/components/schemas/Role"
        cell_id:
          type: [integer, "null"]
          format: int64
          description: The cell of a gateway token.
        created_by:
          type: string
          description: Name of the token that created it, or `cli`.
        created_at:
          type: string
          format: date-time
        expires_at:
          type: [string, "null"]
          format: date-time
        revoked_at:
          type: [string, "null"]
          format: date-time
    TokenInput:
      type: object
      additionalProperties: false
      required: [name, role]
      properties:
        name:
          type: string
          pattern: "^[A-Za-z0-9._@-]{1,64}$"
        role:
          $ref: "#/components/schemas/Role"
        cell_id:
          type: [integer, "null"]
          format: int64
          minimum: 1
          description: Required for a gateway token, refused for the other roles.
        expires_in_s:
          type: [integer, "null"]
          minimum: 1
          maximum: 316224000
          description: Lifetime from now [s]; a token without one never expires.
    CreatedToken:
      type: object
      required: [token, secret]
      properties:
        token:
          $ref: "#/components/schemas/Token"
        secret:
          type: string
          pattern: "^ctk_[A-Za-z0-9_-]{43}$"
          description: "Send as `Authorization: Bearer <secret>`; shown this once."
    TokenList:
      type: object
      required: [tokens]
      properties:
        tokens:
          type: array
          items:
            $ref: "#/components/schemas/Token"
    LoginInput:
      type: object
      additionalProperties: false
      required: [token]
      properties:
        token:
          type: string
    Me:
      type: object
      required: [name, role, cell_id, token_id]
      properties:
        name:
          type: string
          description: Name of the token, or `anonymous` (loopback without a token).
        role:
          $ref: "#/components/schemas/Role"
        cell_id:
          type: [integer, "null"]
          format: int64
        token_id:
          type: [integer, "null"]
          format: int64
    AuditEvent:
      type: object
      required: [audit_event_id, actor, token_id, role, method, path, status, request_id, created_at]
      properties:
        audit_event_id:
          type: integer
          format: int64
        actor:
          type: string
        token_id:
          type: [integer, "null"]
          format: int64
        role:
          $ref: "#/components/schemas/Role"
        method:
          type: string
        path:
          type: string
        status:
          type: integer
        request_id:
          type: [string, "null"]
          description: The `x-request-id` of the request, as in the log.
        created_at:
          type: string
          format: date-time
    AuditList:
      type: object
      required: [events]
      properties:
        events:
          type: array
          items:
            $ref: "#/components/schemas/AuditEvent"
    MeasurementOrigin:
      type: object
      required: [cycle, posted_by, received_at]
      properties:
        cycle:
          type: integer
        posted_by:
          type: [string, "null"]
          description: Name of the token that posted it (`anonymous` on loopback without one).
        received_at:
          type: string
          format: date-time
    Health:
      type: object
      description: The service runs and its database answers.
      required: [status]
      properties:
        status:
          type: string
          const: ok
    Problem:
      type: object
      description: |
        RFC 9457 problem details. Extension members carry the values of the detail that a
        client acts on.
      required: [type, title, status, detail]
      properties:
        type:
          type: string
          format: uri-reference
          description: Kind of problem, e.g. `urn:cycletune:problem:validation`.
        title:
          type: string
        status:
          type: integer
        detail:
          type: string
        field:
          type: string
          description: Path of the offending value in the request body.
        pending_cycle:
          type: integer
          description: |
            409 on a measurement: the cycle the session waits for (absent once nothing is
            pending, e.g. after a cancel).
        state:
          type: string
          description: 409 from `next` while the session is paused - `paused`.
        limit_bytes:
          type: integer
          description: 413, when the limit is known where the body was refused - the body limit [bytes].
        smallest_budget:
          type: number
          description: 422 on an infeasible budget, when one exists - the smallest feasible budget [K·s].
    CellInput:
      type: object
      description: |
        A cell as sent by a client. The read-only members of a Cell (`cell_id`, `created_at`,
        `updated_at`) are accepted and ignored, so that a cell read with GET can be edited and
        sent back with PUT; any other unknown member is rejected.
      additionalProperties: false
      required: [name, robot, thermal]
      properties:
        name:
          $ref: "#/components/schemas/Name"
        robot:
          $ref: "#/components/schemas/Robot"
        thermal:
          $ref: "#/components/schemas/Thermal"
        cell_id:
          readOnly: true
        created_at:
          readOnly: true
        updated_at:
          readOnly: true
    Cell:
      type: object
      required: [cell_id, name, robot, thermal, created_at, updated_at]
      properties:
        cell_id:
          type: integer
          format: int64
        name:
          $ref: "#/components/schemas/Name"
        robot:
          $ref: "#/components/schemas/Robot"
        thermal:
          $ref: "#/components/schemas/Thermal"
        created_at:
          $ref: "#/components/schemas/Timestamp"
        updated_at:
          $ref: "#/components/schemas/Timestamp"
    CellList:
      type: object
      required: [cells]
      properties:
        cells:
          type: array
          items:
            $ref: "#/components/schemas/Cell"
    Name:
      type: string
      minLength: 1
      maxLength: 200
      description: Label as the plant knows it; not blank, no control characters.
    Timestamp:
      type: string
      format: date-time
      description: UTC, RFC 3339, millisecond resolution.
    Robot:
      description: |
        The robot, tagged by `kind`: independent axes, a serial arm in DH parameters, a URDF
        document, or a built-in model. Unknown members are rejected at any depth.
      oneOf:
        - $ref: "#/components/schemas/IndependentAxesRobot"
        - $ref: "#/components/schemas/SerialArmRobot"
        - $ref: "#/components/schemas/UrdfRobot"
        - $ref: "#/components/schemas/BuiltinRobot"
      discriminator:
        propertyName: kind
        mapping:
          independent_axes: "#/components/schemas/IndependentAxesRobot"
          serial_arm: "#/components/schemas/SerialArmRobot"
          urdf: "#/components/schemas/UrdfRobot"
          builtin: "#/components/schemas/BuiltinRobot"
    IndependentAxesRobot:
      type: object
      description: |
        Decoupled axes without gravity, each with the single-axis dynamics
        Γ = J q̈ + F_v q̇ + F_s sign(q̇) (horizontal axes, like the first axis of an Rx90 in flat
        configuration).
      additionalProperties: false
      required: [kind, axes]
      properties:
        kind:
          type: string
          const: independent_axes
        axes:
          type: array
          minItems: 1
          items:
            $ref: "#/components/schemas/Axis"
    Axis:
      type: object
      required: [inertia, viscous, coulomb, limits]
      properties:
        inertia:
          type: number
          exclusiveMinimum: 0
          description: Inertia J seen at the joint, rotor through the gear included [kg·m²].
        viscous:
          type: number
          minimum: 0
          description: Viscous friction F_v [N·m·s/rad].
        coulomb:
          type: number
          minimum: 0
          description: Coulomb friction F_s [N·m].
        limits:
          $ref: "#/components/schemas/JointLimits"
    JointLimits:
      type: object
      required: [position_min, position_max, velocity, acceleration, torque]
      properties:
        position_min:
          type: number
          description: Lowest joint position [rad].
        position_max:
          type: number
          description: Highest joint position [rad]; greater than position_min.
        velocity:
          type: number
          exclusiveMinimum: 0
          description: Largest joint speed [rad/s].
        acceleration:
          type: number
          exclusiveMinimum: 0
          description: |
            Largest joint acceleration while the joint speeds up or starts [rad/s²]; it also
            caps braking when `deceleration` is not given.
        deceleration:
          type: number
          exclusiveMinimum: 0
          description: |
            Largest joint deceleration while the joint slows down (q̈·q̇ < 0) [rad/s²], for
            controllers that brake at another rate than they speed up; absent means
            `acceleration`. BANG-zero-BANG motions brake at it; the spline and convex generators,
            whose constraints cannot tell braking from speeding up, hold |q̈| to the smaller of
            the two; a joint that turns back along a curved path is held to the smaller at
            every instant.
        torque:
          type: number
          exclusiveMinimum: 0
          description: Largest joint torque [N·m].
    Thermal:
      type: object
      description: |
        Thermal model: for each representative point j (a motor winding, a gearbox),
        the stabilized temperature is T_amb + Σ_k A_jk·I_k + B_jk·V_k + γ_j, with I_k the mean
        over the cycle of the squared torque of axis k and V_k the mean squared velocity.
        Each point needs a budget: T_max,j > T_amb + γ_j.
      additionalProperties: false
      required: [a, b, gamma, ambient_temperature_c, max_temperature_c]
      properties:
        a:
          description: |
            A, one row per point, one column per axis [K/(N·m)²]; or the per-axis shorthand, a
            flat list with one entry per axis: one point per axis, heated by that axis alone
            (the diagonal matrix).
          anyOf:
            - $ref: "#/components/schemas/ThermalMatrix"
            - $ref: "#/components/schemas/ThermalDiagonal"
        b:
          description: |
            B, one row per point, one column per axis [K/(rad/s)²]; or the per-axis shorthand,
            as for `a`.
          anyOf:
            - $ref: "#/components/schemas/ThermalMatrix"
            - $ref: "#/components/schemas/ThermalDiagonal"
        gamma:
          type: array
          minItems: 1
          description: Constant rise γ per point (brake coils) [K].
          items:
            type: number
        ambient_temperature_c:
          type: number
          description: Ambient temperature [°C].
        max_temperature_c:
          type: array
          minItems: 1
          description: Maximum authorized temperature per point [°C].
          items:
            type: number
    Readiness:
      type: object
      description: A ready server.
      required: [status, migrations]
      properties:
        status:
          type: string
          const: ready
        migrations:
          type: integer
          minimum: 0
          description: Migrations applied, all of this binary's.
    ThermalMatrix:
      type: array
      minItems: 1
      description: One row per point, one column per axis.
      items:
        type: array
        items:
          type: number
    ThermalDiagonal:
      type: array
      minItems: 1
      description: One entry per axis; point j is heated by axis j alone.
      items:
        type: number
    # Robot kinds, thermal identification and prediction (issue 3), profiles (issue 4).
    SerialArmRobot:
      type: object
      description: |
        Serial arm from Denavit–Hartenberg parameters (eq. 23, inverse dynamics by recursive
        Newton–Euler). Every inertia tensor must be physically consistent (positive definite,
        principal moments obeying the triangle inequality); masses >= 0.
      additionalProperties: false
      required: [kind, links]
      properties:
        kind:
          type: string
          const: serial_arm
        convention:
          type: string
          enum: [standard, modified]
          default: standard
          description: "`standard` (distal, Paul/Corke) or `modified` (proximal, Craig)."
        gravity:
          type: array
          items: {type: number}
          minItems: 3
          maxItems: 3
          description: Gravity in the base frame [m/s²]; (0, 0, −9.80665) by default.
        links:
          type: array
          minItems: 1
          items:
            $ref: "#/components/schemas/DhLink"
        payload:
          $ref: "#/components/schemas/RigidBody"
    DhLink:
      type: object
      additionalProperties: false
      required: [a, alpha, d, body, limits]
      properties:
        a: {type: number, description: "Link length [m]."}
        alpha: {type: number, description: "Link twist [rad]."}
        d: {type: number, description: "Link offset [m]."}
        offset: {type: number, default: 0, description: "Joint angle offset, θ = q + offset [rad]."}
        body:
          $ref: "#/components/schemas/RigidBody"
        rotor_inertia: {type: number, default: 0, description: "Rotor inertia, motor side [kg·m²]."}
        gear_ratio: {type: number, default: 1, description: "Motor speed / joint speed [-]."}
        viscous: {type: number, default: 0, description: "Viscous friction, joint side [N·m·s/rad]."}
        coulomb: {type: number, default: 0, description: "Coulomb friction, joint side [N·m]."}
        limits:
          $ref: "#/components/schemas/JointLimits"
    RigidBody:
      type: [object, "null"]
      additionalProperties: false
      required: [mass, center_of_mass, inertia]
      properties:
        mass: {type: number, minimum: 0, description: "Mass [kg]."}
        center_of_mass:
          type: array
          items: {type: number}
          minItems: 3
          maxItems: 3
          description: Centre of mass in the link (or flange) frame [m].
        inertia:
          $ref: "#/components/schemas/Inertia"
    Inertia:
      type: object
      additionalProperties: false
      description: Inertia tensor about the centre of mass, in the link frame [kg·m²].
      required: [ixx, iyy, izz]
      properties:
        ixx: {type: number}
        iyy: {type: number}
        izz: {type: number}
        ixy: {type: number, default: 0}
        ixz: {type: number, default: 0}
        iyz: {type: number, default: 0}
    UrdfRobot:
      type: object
      description: |
        Serial arm from a URDF document: one unbranched chain of revolute or continuous joints
        (fixed joints weld links). Loops, branches, missing links and other joint types are
        rejected with `field` = `robot.urdf` and the joint or link named in `detail`.
      additionalProperties: false
      required: [kind, urdf]
      properties:
        kind:
          type: string
          const: urdf
        urdf:
          type: string
          description: The URDF XML text.
        options:
          type: object
          additionalProperties: false
          properties:
            gravity:
              type: array
              items: {type: number}
              minItems: 3
              maxItems: 3
              description: Gravity in the root link frame [m/s²].
            rotor_inertia:
              type: array
              items: {type: number}
              description: Rotor inertia per moving joint, motor side [kg·m²].
            gear_ratio:
              type: array
              items: {type: number}
              description: Gear ratio per moving joint [-].
            default_acceleration:
              type: [number, "null"]
              description: Acceleration limit for joints whose URDF gives none [rad/s²].
            acceleration:
              type: array
              items: {type: number, exclusiveMinimum: 0}
              description: |
                Acceleration limit per moving joint, as the controller's data sheet gives them
                [rad/s²]: one per moving joint, in chain order; it wins over the URDF and
                `default_acceleration`. It also caps braking unless `deceleration` is given.
            deceleration:
              type: array
              items: {type: number, exclusiveMinimum: 0}
              description: |
                Deceleration limit per moving joint [rad/s²]: one per moving joint, in chain
                order, for controllers that brake at another rate than they speed up (see
                JointLimits.deceleration). Absent or empty: the acceleration limits cap braking.
            payload:
              $ref: "#/components/schemas/RigidBody"
              description: |
                Payload in the frame of the tip link: the last link of the chain, past any fixed
                flange or tool links (its center of mass and inertia are given in that frame).
    BuiltinRobot:
      type: object
      description: |
        A built-in model: `rx90_axis1` (one horizontal axis like the Rx90's axis 1) or
        `puma560` (Corke's Puma 560 parameters); a payload on the flange for the arm.
      additionalProperties: false
      required: [kind, model]
      properties:
        kind:
          type: string
          const: builtin
        model:
          type: string
          enum: [rx90_axis1, puma560]
        payload:
          $ref: "#/components/schemas/RigidBody"
    CalibrationRun:
      type: object
      additionalProperties: false
      required: [mean_sq_torque, mean_sq_velocity, ambient_temperature_c, stabilized_temperature_c]
      properties:
        mean_sq_torque:
          type: array
          items: {type: number, minimum: 0, maximum: 1.0e12}
          description: I_k, mean over the cycle of the squared torque, per axis [N²·m²].
        mean_sq_velocity:
          type: array
          items: {type: number, minimum: 0, maximum: 1.0e12}
          description: V_k, mean squared velocity, per axis [rad²/s²].
        ambient_temperature_c:
          type: number
          minimum: -60
          maximum: 400
          description: Ambient temperature during the run [°C].
        stabilized_temperature_c:
          type: array
          items: {type: number, minimum: -60, maximum: 400}
          description: Stabilized temperature measured at each point [°C].
    IdentificationRequest:
      type: object
      additionalProperties: false
      required: [runs]
      properties:
        runs:
          type: array
          maxItems: 10000
          items:
            $ref: "#/components/schemas/CalibrationRun"
        confidence:
          type: number
          minimum: 0.5
          maximum: 0.999999
          default: 0.95
          description: Confidence level of the intervals; closer to 1 the Student quantile grows without bound.
        non_negative_resistances:
          type: boolean
          default: false
          description: Fit A >= 0 and B >= 0 (constrained least squares).
    Estimate:
      type: object
      required: [value, std_error, lower, upper]
      properties:
        value: {type: number}
        std_error: {type: number}
        lower: {type: number, description: "Lower end of the confidence interval."}
        upper: {type: number, description: "Upper end of the confidence interval."}
    Identification:
      type: object
      required: [cell_id, applied, a, b, gamma, residual_std_k, degrees_of_freedom, confidence, t_quantile, mean_relative_error, max_relative_error, warnings, at_bound, thermal]
      properties:
        cell_id: {type: integer}
        applied: {type: boolean, description: "True when the fitted model was stored on the cell."}
        a:
          type: array
          description: A, points × axes [K/(N·m)²].
          items: {type: array, items: {$ref: "#/components/schemas/Estimate"}}
        b:
          type: array
          description: B, points × axes [K/(rad/s)²].
          items: {type: array, items: {$ref: "#/components/schemas/Estimate"}}
        gamma:
          type: array
          description: γ per point [K].
          items: {$ref: "#/components/schemas/Estimate"}
        residual_std_k: {type: array, items: {type: number}, description: "Residual standard deviation per point [K]."}
        degrees_of_freedom: {type: integer}
        confidence: {type: number}
        t_quantile: {type: number, description: "Student quantile of the intervals."}
        mean_relative_error: {type: number, description: "Mean |ΔT predicted − measured| / ΔT measured [-]."}
        max_relative_error: {type: number}
        warnings:
          type: array
          description: Parameters whose interval contains zero.
          items:
            type: object
            required: [parameter, message]
            properties:
              parameter: {type: string}
              message: {type: string}
        at_bound: {type: array, items: {type: string}, description: "Parameters held at zero by non_negative_resistances."}
        thermal:
          description: The fitted model with the cell's ambient and maximum temperatures (what apply=true stores); null when it leaves no budget.
          oneOf:
            - $ref: "#/components/schemas/Thermal"
            - type: "null"
        thermal_error: {type: string}
    PredictionRequest:
      type: object
      additionalProperties: false
      description: |
        The cycle's `trace`, or its `mean_squares`; a member that is null counts as absent.
      properties:
        trace:
          type: [object, "null"]
          additionalProperties: false
          required: [timestamps, torque, velocity]
          properties:
            timestamps:
              type: array
              items: {type: number}
              description: Sample times, strictly increasing, at most 200000, spanning at most 1e6 [s].
            torque:
              type: array
              description: Torque per axis and sample, linear between samples [N·m].
              items: {type: array, items: {type: number, minimum: -1.0e6, maximum: 1.0e6}}
            velocity:
              type: array
              description: Velocity per axis and sample, linear between samples [rad/s].
              items: {type: array, items: {type: number, minimum: -1.0e6, maximum: 1.0e6}}
        quadrature:
          type: [string, "null"]
          enum: [trapezoid, linear_interpolant, simpson, null]
          description: |
            `linear_interpolant`: exact ∫x² of the signal linear between samples, Σ h(a² + ab +
            b²)/3. `trapezoid`: eq. (36), Σ h(a² + b²)/2. `simpson`: composite Simpson on x²,
            evenly spaced timestamps only (steps within 1e-6 of the mean step), else a 422.
            With a trace only (a 422 with `mean_squares`); absent or null: `linear_interpolant`.
        mean_squares:
          type: [object, "null"]
          additionalProperties: false
          required: [mean_sq_torque, mean_sq_velocity]
          properties:
            mean_sq_torque: {type: array, items: {type: number, minimum: 0, maximum: 1.0e12}, description: "I_k per axis [N²·m²]."}
            mean_sq_velocity: {type: array, items: {type: number, minimum: 0, maximum: 1.0e12}, description: "V_k per axis [rad²/s²]."}
            duration: {type: [number, "null"], exclusiveMinimum: 0, maximum: 1.0e6, description: "Cycle time [s]."}
    Prediction:
      type: object
      required: [cell_id, mean_sq_torque, mean_sq_velocity, duration, stabilized_temperature_c, max_temperature_c, margin_k, constraint, limiting_point, within_limits]
      properties:
        cell_id: {type: integer}
        mean_sq_torque: {type: array, items: {type: number}}
        mean_sq_velocity: {type: array, items: {type: number}}
        duration: {type: [number, "null"], description: "Cycle time [s]."}
        stabilized_temperature_c: {type: array, items: {type: number}}
        max_temperature_c: {type: array, items: {type: number}}
        margin_k: {type: array, items: {type: number}, description: "T_max − stabilized temperature per point [K]."}
        constraint: {type: [array, "null"], items: {type: number}, description: "Eq. (7) per point, −margin·t_c [K·s]."}
        limiting_point: {type: integer}
        within_limits: {type: boolean}
    ProfileRequest:
      type: object
      additionalProperties: false
      required: [motion, generator]
      description: A member that is null counts as absent.
      properties:
        cell_id: {type: [integer, "null"], description: "A stored cell (instead of robot and thermal)."}
        robot:
          oneOf:
            - $ref: "#/components/schemas/Robot"
            - type: "null"
        thermal:
          oneOf:
            - $ref: "#/components/schemas/Thermal"
            - type: "null"
        motion:
          type: object
          additionalProperties: false
          description: "`start` and `end` [rad], or `waypoints` [rad] of a C² spline path."
          properties:
            start: {type: [array, "null"], items: {type: number}}
            end: {type: [array, "null"], items: {type: number}}
            waypoints: {type: [array, "null"], items: {type: array, items: {type: number}}}
        generator:
          $ref: "#/components/schemas/ProfileGenerator"
        budget: {type: number, default: 0, description: "Budget p of problem (6) [K·s]."}
        sample_period: {type: [number, "null"], exclusiveMinimum: 0, description: "Period of the samples [s]."}
        joint_limits:
          type: string
          enum: [enforce, ignore]
          default: enforce
          description: Whether the cell's joint velocity, acceleration and torque limits hold.
    ProfileGenerator:
      description: |
        The generator of one profile and its settings, tagged by `kind`: BANG-zero-BANG from
        given limits (the budget is only reported against), the analytic thermal optimum of a
        single axis (§4.1.2), the optimal cubic-spline time law (§4.2), or the convex
        time-optimal generator (piecewise-constant path acceleration on a grid).
      oneOf:
        - $ref: "#/components/schemas/BangZeroBangProfileGenerator"
        - $ref: "#/components/schemas/AnalyticProfileGenerator"
        - $ref: "#/components/schemas/SplineProfileGenerator"
        - $ref: "#/components/schemas/ConvexProfileGenerator"
      discriminator:
        propertyName: kind
        mapping:
          bang_zero_bang: "#/components/schemas/BangZeroBangProfileGenerator"
          analytic: "#/components/schemas/AnalyticProfileGenerator"
          spline: "#/components/schemas/SplineProfileGenerator"
          convex: "#/components/schemas/ConvexProfileGenerator"
    BangZeroBangProfileGenerator:
      type: object
      additionalProperties: false
      required: [kind, limits]
      properties:
        kind:
          type: string
          const: bang_zero_bang
        limits:
          $ref: "#/components/schemas/BangZeroBangLimits"
    BangZeroBangLimits:
      description: |
        The limits of a BANG-zero-BANG profile, tagged by `kind`: along the path abscissa λ, per
        joint (the most limiting joint decides), or as percentages of the cell's joint limits.
      oneOf:
        - $ref: "#/components/schemas/PathBangZeroBangLimits"
        - $ref: "#/components/schemas/JointBangZeroBangLimits"
        - $ref: "#/components/schemas/PercentBangZeroBangLimits"
      discriminator:
        propertyName: kind
        mapping:
          path: "#/components/schemas/PathBangZeroBangLimits"
          joint: "#/components/schemas/JointBangZeroBangLimits"
          percent: "#/components/schemas/PercentBangZeroBangLimits"
    PathBangZeroBangLimits:
      type: object
      additionalProperties: false
      required: [kind, velocity, acceleration, deceleration]
      properties:
        kind:
          type: string
          const: path
        velocity: {type: number, exclusiveMinimum: 0, description: "Largest path speed [1/s]."}
        acceleration: {type: number, exclusiveMinimum: 0, description: "Path acceleration [1/s²]."}
        deceleration: {type: number, exclusiveMinimum: 0, description: "Path deceleration [1/s²]."}
    JointBangZeroBangLimits:
      type: object
      additionalProperties: false
      required: [kind, velocity, acceleration, deceleration]
      properties:
        kind:
          type: string
          const: joint
        velocity:
          type: array
          description: Joint speed limits, one per axis [rad/s].
          items: {type: number, exclusiveMinimum: 0}
        acceleration:
          type: array
          description: Joint acceleration limits, one per axis [rad/s²].
          items: {type: number, exclusiveMinimum: 0}
        deceleration:
          type: array
          description: Joint deceleration limits, one per axis [rad/s²].
          items: {type: number, exclusiveMinimum: 0}
    PercentBangZeroBangLimits:
      type: object
      additionalProperties: false
      required: [kind, acceleration_pct, velocity_pct, deceleration_pct]
      properties:
        kind:
          type: string
          const: percent
        acceleration_pct: {type: number, exclusiveMinimum: 0, maximum: 100, description: "Acceleration [% of the joint acceleration limits]."}
        velocity_pct: {type: number, exclusiveMinimum: 0, maximum: 100, description: "Velocity [% of the joint velocity limits]."}
        deceleration_pct: {type: number, exclusiveMinimum: 0, maximum: 100, description: "Deceleration [% of the joint acceleration limits]."}
    AnalyticProfileGenerator:
      type: object
      additionalProperties: false
      required: [kind]
      properties:
        kind:
          type: string
          const: analytic
    SplineProfileGenerator:
      type: object
      additionalProperties: false
      required: [kind]
      properties:
        kind:
          type: string
          const: spline
        settings:
          $ref: "#/components/schemas/SplineSettings"
    SplineSettings:
      type: object
      additionalProperties: false
      description: Settings of the spline generator; `false` opts out of one joint limit.
      properties:
        knots: {type: integer, minimum: 4, maximum: 64, default: 32, description: "Knots n of the time law."}
        enforce_velocity: {type: boolean, default: true}
        enforce_acceleration: {type: boolean, default: true}
        enforce_torque: {type: boolean, default: true}
        max_iterations: {type: integer, minimum: 0, maximum: 500, default: 200, description: "Most SQP iterations."}
    ConvexProfileGenerator:
      type: object
      additionalProperties: false
      required: [kind]
      description: |
        The fastest motion along the path under the budget and the enforced joint limits, with
        constant path acceleration between grid abscissae s_i = (1 − cos(πi/N))/2: sequential
        second-order cone programs in the path speeds (Verscheure et al. 2009; Debrouwere et al.
        2013), the law verified densely like every other. The law is `piecewise_acceleration`.
      example: {kind: convex, settings: {grid_points: 100}}
      properties:
        kind:
          type: string
          const: convex
        settings:
          $ref: "#/components/schemas/ConvexSettings"
    ConvexSettings:
      type: object
      additionalProperties: false
      description: Settings of the convex generator; `false` opts out of one joint limit.
      properties:
        grid_points: {type: integer, minimum: 8, maximum: 2000, default: 100, description: "Grid points N + 1, both ends included."}
        enforce_velocity: {type: boolean, default: true}
        enforce_acceleration: {type: boolean, default: true}
        enforce_torque: {type: boolean, default: true}
        max_iterations: {type: integer, minimum: 1, maximum: 200, default: 60, description: "Most convex programs solved."}
    TimeLaw:
      description: |
        The time law λ(t) ∈ [0, 1] along the path, tagged by `kind`: BANG-zero-BANG phases, the
        analytic optimum's rate, the spline's knots and intervals, or the grid of the convex
        generator.
      oneOf:
        - $ref: "#/components/schemas/BangZeroBangLaw"
        - $ref: "#/components/schemas/AnalyticLaw"
        - $ref: "#/components/schemas/SplineLaw"
        - $ref: "#/components/schemas/PiecewiseAccelerationLaw"
      discriminator:
        propertyName: kind
        mapping:
          bang_zero_bang: "#/components/schemas/BangZeroBangLaw"
          analytic: "#/components/schemas/AnalyticLaw"
          spline: "#/components/schemas/SplineLaw"
          piecewise_acceleration: "#/components/schemas/PiecewiseAccelerationLaw"
    BangZeroBangLaw:
      type: object
      required: [kind, acceleration, deceleration, peak_speed, accel_time, cruise_time, decel_time]
      properties:
        kind:
          type: string
          const: bang_zero_bang
        acceleration: {type: number, description: "Path acceleration [1/s²]."}
        deceleration: {type: number, description: "Path deceleration [1/s²]."}
        peak_speed: {type: number, description: "Path speed reached [1/s]."}
        accel_time: {type: number, description: "Duration of the acceleration phase [s]."}
        cruise_time: {type: number, description: "Duration of the cruise phase [s]."}
        decel_time: {type: number, description: "Duration of the deceleration phase [s]."}
    AnalyticLaw:
      type: object
      required: [kind, duration, rate]
      properties:
        kind:
          type: string
          const: analytic
        duration: {type: number, description: "t_f [s]."}
        rate: {type: number, description: "Rate u = √r of eq. (20–21) [1/s]."}
    SplineLaw:
      type: object
      required: [kind, knots, intervals, start_speed, end_speed, knot_accelerations, times]
      properties:
        kind:
          type: string
          const: spline
        knots: {type: array, items: {type: number}, description: "Abscissae Λ_i, from 0 to 1 [-]."}
        intervals: {type: array, items: {type: number}, description: "Interval lengths h_j [s]."}
        start_speed: {type: number, description: "Path speed at the start [1/s]."}
        end_speed: {type: number, description: "Path speed at the end [1/s]."}
        knot_accelerations: {type: array, items: {type: number}, description: "λ̈ at the knots [1/s²]."}
        times: {type: array, items: {type: number}, description: "Knot times t_i [s]."}
    PiecewiseAccelerationLaw:
      type: object
      description: |
        Constant path acceleration a_i between grid abscissae s_i: on [t_i, t_{i+1}],
        τ = t − t_i, λ = s_i + v_iτ + a_iτ²/2, λ̇ = v_i + a_iτ, λ̈ = a_i.
      required: [kind, abscissae, speeds, accelerations, times]
      properties:
        kind:
          type: string
          const: piecewise_acceleration
        abscissae: {type: array, items: {type: number}, description: "Grid abscissae s_i, from 0 to 1 [-]."}
        speeds: {type: array, items: {type: number}, description: "Path speeds v_i at the abscissae, 0 at both ends [1/s]."}
        accelerations: {type: array, items: {type: number}, description: "Path acceleration a_i of each interval [1/s²]."}
        times: {type: array, items: {type: number}, description: "Times t_i at the abscissae [s]."}
    ProfileEvaluation:
      type: object
      description: Thermal integrals and peaks of one profile.
      required: [duration, int_sq_torque, int_sq_velocity, constraint, stabilized_temperature_c, peak_torque, peak_velocity, peak_acceleration]
      properties:
        duration: {type: number, description: "t_f [s]."}
        int_sq_torque: {type: array, items: {type: number}, description: "∫Γ_k² dt per axis [N²·m²·s]."}
        int_sq_velocity: {type: array, items: {type: number}, description: "∫q̇_k² dt per axis [rad²/s]."}
        constraint: {type: array, items: {type: number}, description: "Row of problem (6) per thermal point [K·s]."}
        stabilized_temperature_c: {type: array, items: {type: number}, description: "Stabilized temperature per point of the motion repeated alone [°C]."}
        peak_torque: {type: array, items: {type: number}, description: "Peak |Γ_k| per axis [N·m]."}
        peak_velocity: {type: array, items: {type: number}, description: "Peak |q̇_k| per axis [rad/s]."}
        peak_acceleration: {type: array, items: {type: number}, description: "Peak |q̈_k| per axis [rad/s²]."}
    LimitExcess:
      type: object
      required: [joint, quantity, peak, limit, time]
      properties:
        joint: {type: integer}
        quantity: {type: string, enum: [velocity, acceleration, deceleration, torque]}
        peak: {type: number, description: "Maximum over the motion of |q̇|, |q̈| (while the joint speeds up for acceleration, while it slows down for deceleration) or |Γ| [rad/s, rad/s², N·m]."}
        limit: {type: number, description: "The joint's limit [same unit]."}
        time: {type: number, description: "When the peak is reached [s]."}
    Profile:
      type: object
      required: [duration, active_limit, law, evaluation, budget_margin, samples, solver, joint_limits]
      properties:
        duration: {type: number, description: "t_f [s]."}
        active_limit: {type: string, enum: [thermal, velocity, acceleration, torque, none]}
        law:
          $ref: "#/components/schemas/TimeLaw"
        evaluation:
          $ref: "#/components/schemas/ProfileEvaluation"
        budget_margin: {type: number, description: "Budget minus the largest constraint row [K·s]."}
        samples:
          type: array
          items:
            type: object
            required: [time, path, position, velocity, acceleration, torque]
            properties:
              time: {type: number}
              path:
                type: object
                description: Path abscissa λ [-], speed λ̇ [1/s] and acceleration λ̈ [1/s²].
                required: [position, speed, acceleration]
                properties:
                  position: {type: number}
                  speed: {type: number}
                  acceleration: {type: number}
              position: {type: array, items: {type: number}}
              velocity: {type: array, items: {type: number}}
              acceleration: {type: array, items: {type: number}}
              torque: {type: array, items: {type: number}}
        solver:
          type: [object, "null"]
          description: What the optimizer of the spline (SQP) or convex generator (convex programs) did.
        joint_limits:
          type: object
          required: [mode, exceeded]
          properties:
            mode: {type: string, enum: [enforce, ignore]}
            exceeded:
              type: array
              description: Every joint limit the profile exceeds (empty when enforced).
              items:
                $ref: "#/components/schemas/LimitExcess"
    TaskInput:
      type: object
      description: |
        A task as sent by a client. The read-only members of a Task (`task_id`, `cell_id`,
        `created_at`, `updated_at`) are accepted and ignored, so that a task read with GET can be
        edited and sent back with PUT; any other unknown member is rejected.
      additionalProperties: false
      required: [name, motions]
      properties:
        name:
          $ref: "#/components/schemas/Name"
        motions:
          type: array
          minItems: 2
          maxItems: 100
          description: The motions of one cycle, in order; the chain closes on itself. At most 100.
          items:
            $ref: "#/components/schemas/Motion"
        task_id:
          readOnly: true
        cell_id:
          readOnly: true
        created_at:
          readOnly: true
        updated_at:
          readOnly: true
    Task:
      type: object
      required: [task_id, cell_id, name, motions, created_at, updated_at]
      properties:
        task_id:
          type: integer
          format: int64
        cell_id:
          type: integer
          format: int64
        name:
          $ref: "#/components/schemas/Name"
        motions:
          type: array
          items:
            $ref: "#/components/schemas/Motion"
        created_at:
          $ref: "#/components/schemas/Timestamp"
        updated_at:
          $ref: "#/components/schemas/Timestamp"
    TaskList:
      type: object
      required: [tasks]
      properties:
        tasks:
          type: array
          items:
            $ref: "#/components/schemas/Task"
    Motion:
      type: object
      description: A straight line in joint space from `start` to `end`, then a wait.
      additionalProperties: false
      required: [start, end, dwell_s, nominal]
      properties:
        start:
          type: array
          description: Joint positions at the start, one per axis [rad].
          items:
            type: number
        end:
          type: array
          description: Joint positions at the end, one per axis [rad].
          items:
            type: number
        dwell_s:
          type: number
          minimum: 0
          description: Wait at `end` before the next motion [s].
        nominal:
          $ref: "#/components/schemas/Nominal"
    Nominal:
      type: object
      description: |
        The controller settings used without cycletune, as percentages of the joint limits
        (the most limiting joint decides).
      additionalProperties: false
      required: [acceleration_pct, velocity_pct, deceleration_pct]
      properties:
        acceleration_pct:
          type: number
          exclusiveMinimum: 0
          maximum: 100
          description: Acceleration [% of the joint acceleration limits].
        velocity_pct:
          type: number
          exclusiveMinimum: 0
          maximum: 100
          description: Cruise velocity [% of the joint velocity limits].
        deceleration_pct:
          type: number
          exclusiveMinimum: 0
          maximum: 100
          description: Deceleration [% of the joint deceleration limits, which are the acceleration limits unless the cell gives its own].
    # Optimization sessions (issue 6).
    SessionStart:
      type: object
      description: |
        The task to optimize and the session's settings; every setting but `generator` has a
        default. Unknown members are rejected; a setting that is null takes its default.
      additionalProperties: false
      required: [task_id, generator]
      properties:
        task_id:
          type: integer
          format: int64
          minimum: 1
          description: The task of the cell to optimize.
        generator:
          $ref: "#/components/schemas/SessionGenerator"
        penalty:
          $ref: "#/components/schemas/PenaltySettings"
        stop:
          $ref: "#/components/schemas/StopRule"
        rho_begin:
          type: [number, "null"]
          exclusiveMinimum: 0
          maximum: 1
          default: 0.15
          description: Initial trust-region radius of NEWUOA, in units of the parameter box half-width [-].
        cycles_per_evaluation:
          type: [integer, "null"]
          minimum: 1
          maximum: 100
          default: 1
          description: Cycles measured and averaged per evaluation.
        sample_period_s:
          type: [number, "null"]
          minimum: 0.0001
          maximum: 1
          default: 0.004
          description: Sample period of the gateway, for the samples of spline motions [s].
        safety:
          $ref: "#/components/schemas/SafetySettings"
        strategy:
          oneOf:
            - $ref: "#/components/schemas/SessionStrategy"
            - type: "null"
          description: |
            How the next cycle is picked. `model`: the cell's model, corrected by what was
            measured (modifier adaptation), proposes each cycle, and NEWUOA takes over when the
            model proves too wrong (BANG-zero-BANG sessions only). `derivative_free`: NEWUOA inside
            the penalty method, the paper's upper level. Absent or null: `derivative_free`.
            On a noise-free simulated cell the model strategy ends within 0.03 % of the best
            BANG-zero-BANG cycle in 7 cycles where `derivative_free` takes 65 or more; under
            measurement noise it stays within the limits but may end without a confirmed gain.
    SafetySettings:
      type: object
      additionalProperties: false
      description: |
        How the session stays safe under measurement noise. A cycle counts as within the limits
        only when an upper confidence bound of its stabilized temperature is under T_max; before a
        cycle becomes the result, fresh cycles of it confirm the bound (Student t on the learnt
        noise, normal on a told one). A motor temperature reading above the guard makes the session
        hand out its safest known cycle until a reading is back under it.
      properties:
        confidence:
          type: number
          minimum: 0.5
          maximum: 0.999999
          default: 0.99
          description: Confidence level of the upper bounds [-].
        confirmations:
          type: integer
          minimum: 2
          maximum: 20
          default: 3
          description: Fresh cycles that confirm a result, and cycles of the nominal settings at the start.
        temperature_noise_k:
          type: [array, "null"]
          description: Standard deviation of one cycle's predicted stabilized temperature per point [K], when known; absent, it is learnt from repeated cycles.
          items:
            type: number
            minimum: 0
            maximum: 100
        guard_c:
          type: [array, "null"]
          description: Live guard per point [°C]; absent, T_max.
          items:
            type: number
            minimum: -60
            maximum: 400
    SessionSpec:
      type: object
      description: The settings of a session, defaults filled in.
      required: [generator, penalty, stop, rho_begin, cycles_per_evaluation, sample_period_s, safety]
      properties:
        generator:
          $ref: "#/components/schemas/SessionGenerator"
        penalty:
          $ref: "#/components/schemas/PenaltySettings"
        stop:
          $ref: "#/components/schemas/StopRule"
        rho_begin:
          type: number
        cycles_per_evaluation:
          type: integer
        sample_period_s:
          type: number
        safety:
          $ref: "#/components/schemas/SafetySettings"
        strategy:
          oneOf:
            - $ref: "#/components/schemas/SessionStrategy"
            - type: "null"
          description: The strategy asked for; null for the default (`derivative_free`).
    BudgetSolver:
      type: string
      enum: [convex, spline]
      description: How a budget session generates each motion, as `SplineGenerator.solver` describes.
    SessionStrategy:
      type: string
      enum: [model, derivative_free]
      description: How a session picks its next cycle, as `SessionStart.strategy` describes.
    SessionGenerator:
      description: How motions are generated and which parameters are optimized, tagged by `kind`.
      oneOf:
        - $ref: "#/components/schemas/BangZeroBangGenerator"
        - $ref: "#/components/schemas/SplineGenerator"
      discriminator:
        propertyName: kind
        mapping:
          bang_zero_bang: "#/components/schemas/BangZeroBangGenerator"
          spline: "#/components/schemas/SplineGenerator"
    BangZeroBangGenerator:
      type: object
      description: |
        BANG-zero-BANG motions from the controller's own generator; 3 parameters per motion,
        acceleration, velocity and deceleration as multiples of their nominal values, never
        above 100 % of the joint limits.
      additionalProperties: false
      required: [kind]
      properties:
        kind:
          type: string
          const: bang_zero_bang
        min_scale:
          type: number
          exclusiveMinimum: 0
          exclusiveMaximum: 1
          default: 0.1
          description: Lowest multiple of the nominal settings [-].
        max_scale:
          type: [number, "null"]
          minimum: 1
          description: |
            Highest multiple of the nominal settings set by the user [-]. Absent (the default):
            each setting may go up to 100 % of the joint limits, 100/nominal_pct; never above
            them whatever this says. Absent from the echoed settings when not given.
    SplineGenerator:
      type: object
      description: |
        Time-optimal motions for one thermal budget per motion, the parameters: the complete
        two-level algorithm. Each motion comes from the cubic spline of the paper's §4.2
        (`solver: spline`, the default) or from the convex generator (`solver: convex`).
      additionalProperties: false
      required: [kind]
      properties:
        kind:
          type: string
          const: spline
        solver:
          oneOf:
            - $ref: "#/components/schemas/BudgetSolver"
            - type: "null"
          description: |
            Generator of each motion for its budget. `spline` (the default, also when absent
            or null): the §4.2 cubic
            spline on `knots` knots, by SQP, as in the paper. `convex`: the convex generator of
            `POST /v1/profiles`, constant path acceleration on `grid_points` grid points, every
            joint limit enforced; as short or shorter where joint limits bind, within 0.06 %
            where the budget binds, and it still finds a motion for the smallest budgets, but
            slower where the budget binds. A new session echoes the solver it runs; a session
            stored before this setting existed has none and ran `spline`.
        grid_points:
          type: integer
          minimum: 8
          maximum: 400
          default: 100
          description: |
            Grid points of each convex motion, both ends included (solver `convex`). A cycle's
            convex work is bounded: motions × grid points at most 500 (2 motions: 250, 4: 125,
            10: 50, 18: 27, 62: 8), about 10 s of computation per cycle at most; more is a 422
            on `generator.grid_points` that names the most this task allows, and a task of more
            than 62 motions is a 422 on `generator.solver`.
        knots:
          type: integer
          minimum: 4
          maximum: 64
          default: 16
          description: |
            Knots of each spline time law (solver `spline`). A cycle's spline work is bounded:
            motions × knots² at most 10 240 (2 motions: 64 knots, 10: 32, 40: 16, 100: 10), so that each cycle is
            computed well within a request's timeout; more is a 422 on `generator.knots` that
            names the most this task allows.
        budget_span:
          type: number
          exclusiveMinimum: 0
          default: 1.0
          description: |
            Range of the budgets explored below the nominal ones, in units of the nominal
            motion's duration times the smallest thermal headroom [-].
    PenaltySettings:
      type: object
      additionalProperties: false
      properties:
        method:
          type: string
          enum: [augmented_lagrangian, exponential, courant]
          default: augmented_lagrangian
          description: Penalty method of the upper level.
        initial_penalty:
          type: [number, "null"]
          exclusiveMinimum: 0
          description: Initial σ of every constraint; null for the defaults (100, 50, 1 by method).
        initial_multiplier:
          type: number
          minimum: 0
          default: 0
          description: Initial multiplier λ of every constraint (augmented Lagrangian).
    StopRule:
      type: object
      additionalProperties: false
      properties:
        rho_end:
          type: number
          exclusiveMinimum: 0
          default: 0.01
          description: Final trust-region radius, in units of the parameter box half-width [-]; at most rho_begin.
        max_cycles:
          type: integer
          minimum: 2
          maximum: 100000
          default: 300
          description: |
            Most measured cycles, nominal and retreat cycles included. Cycles × the task's motions
            at most 250 000 (100 motions: 2 500 cycles), which bounds the history; more is a 422
            on `stop.max_cycles` that names the most for the task.
        cycle_time_noise_s:
          type: number
          minimum: 0
          default: 0
          description: Standard deviation of one measured cycle time [s]; gains below it stop the search.
        patience:
          type: [integer, "null"]
          minimum: 1
          description: Evaluations without improvement beyond the noise before stopping; null for max(2n+1, 20).
    SessionState:
      type: string
      enum: [running, paused, converged, stopped, failed, cancelled]
      description: |
        running: waiting for the pending cycle's measurement; paused: held by an operator;
        converged, stopped (stop rule), failed (no feasible start, aborted cycles): ended by the
        optimizer; cancelled: ended by an operator.
    OptimizerState:
      type: string
      enum: [running, converged, stopped, failed]
      description: The optimizer's state; unlike the session's, never paused or cancelled.
    StopReason:
      type: string
      description: |
        Why a session ended. `converged` and `no_improvement` with state `converged` come with
        evidence (every motion of the result bound by a thermal point, a joint limit or a scale
        bound); without it the state is `stopped` and the reason says what ran out:
        `no_improvement` (patience), `trust_region_exhausted` (NEWUOA at rho_end), `max_cycles`,
        `outer_iterations_exhausted`, `penalty_too_weak`.
      enum: [converged, max_cycles, outer_iterations_exhausted, penalty_too_weak, infeasible_start, too_many_aborted_cycles, optimizer_failed, no_improvement, trust_region_exhausted]
    Fleet:
      type: object
      required: [cells, next_after, summary]
      example:
        cells:
          - cell_id: 47
            name: Cell-047
            session: null
        next_after: 5b22616c65727473222c7b22416c65727473223a5b302c302c2243656c6c2d303437225d7d2c34375d
        summary:
          cells: 1000
          running: 812
          attention: 3
          over_limit: 1
          failed: 1
          stalled: 1
          first_attention:
            - cell_id: 613
              name: Press-613
              alerts: [over_limit]
            - cell_id: 212
              name: Paint-212
              alerts: [failed]
            - cell_id: 88
              name: Weld-088
              alerts: [stalled]
      properties:
        next_after:
          description: The `after` of the next page; null on the last one.
          oneOf:
            - type: string
            - type: "null"
        summary:
          $ref: "#/components/schemas/FleetSummary"
        cells:
          type: array
          items:
            type: object
            required: [cell_id, name, session]
            properties:
              cell_id:
                type: integer
              name:
                type: string
              session:
                description: The cell's latest session; null before any.
                oneOf:
                  - $ref: "#/components/schemas/Session"
                  - type: "null"
    FleetSummary:
      type: object
      description: |
        What needs attention across the fleet: counts over every cell that passes the
        filters, on any page, with the alerts of the dashboard. A point is over its limit when
        the last evaluation left it a negative margin; a running session is stalled when its
        gateway posted nothing for 5 minutes (by the server's clock).
      required: [cells, running, attention, over_limit, failed, stalled, first_attention]
      properties:
        cells:
          type: integer
          description: Cells.
        running:
          type: integer
          description: Cells whose latest session is running.
        attention:
          type: integer
          description: Cells with at least one alert.
        over_limit:
          type: integer
          description: Cells whose last evaluation put a thermal point over its limit.
        failed:
          type: integer
          description: Cells whose latest session failed.
        stalled:
          type: integer
          description: Cells whose running session got no measurement for 5 minutes.
        first_attention:
          type: array
          maxItems: 5
          description: The first 5 cells with an alert, in the order of `sort=alerts`.
          items:
            type: object
            required: [cell_id, name, alerts]
            properties:
              cell_id:
                type: integer
                format: int64
              name:
                type: string
              alerts:
                type: array
                description: Its alerts, most urgent first.
                items:
                  type: string
                  enum: [over_limit, failed, stalled]
    Session:
      type: object
      required: [session_id, cell_id, task_id, state, stop_reason, spec, progress, created_at, updated_at]
      properties:
        session_id:
          type: integer
          format: int64
        cell_id:
          type: integer
          format: int64
        task_id:
          type: integer
          format: int64
        state:
          $ref: "#/components/schemas/SessionState"
        stop_reason:
          oneOf:
            - $ref: "#/components/schemas/StopReason"
            - type: "null"
        spec:
          $ref: "#/components/schemas/SessionSpec"
        progress:
          $ref: "#/components/schemas/SessionProgress"
        created_at:
          $ref: "#/components/schemas/Timestamp"
        updated_at:
          $ref: "#/components/schemas/Timestamp"
    SessionProgress:
      type: object
      description: The optimizer's status, for dashboards. Per-point arrays follow the thermal model's points.
      required: [state, phase, cycles_used, evaluations, retreats, constraints, predicted_temperature_c, best_predicted_temperature_c, max_temperature_c, multipliers, penalties, outer_iteration]
      properties:
        state:
          $ref: "#/components/schemas/OptimizerState"
          description: The optimizer's own state (a paused or cancelled session's is running).
        stop_reason:
          oneOf:
            - $ref: "#/components/schemas/StopReason"
            - type: "null"
        phase:
          type: string
          enum: [nominal, start, retreat, optimize, confirm, ended]
        cycles_used:
          type: integer
          description: Cycles measured, aborted ones included.
        evaluations:
          type: integer
        pending_cycle:
          type: [integer, "null"]
          description: Cycle number the session waits for.
        nominal_cycle_time_s:
          type: [number, "null"]
          description: Measured cycle time of the nominal settings [s].
        nominal_feasible:
          type: [boolean, "null"]
          description: Whether the nominal settings were measured within the limits.
        retreats:
          type: integer
          description: Retreats to slower settings made to find a feasible start.
        current_cycle_time_s:
          type: [number, "null"]
          description: Mean cycle time of the last completed evaluation [s].
        best_cycle_time_s:
          type: [number, "null"]
          description: Best cycle time measured within the limits [s].
        gain:
          type: [number, "null"]
          description: 1 − best/nominal [-].
        constraints:
          type: array
          items:
            type: number
          description: Scaled constraint per point of the last evaluation, (T_pred − T_max)/(T_max − γ − T_amb), ≤ 0 within the limit [-].
        predicted_temperature_c:
          type: array
          items:
            type: number
          description: Predicted stabilized temperature per point of the last evaluation [°C].
        best_predicted_temperature_c:
          type: array
          items:
            type: number
          description: Predicted stabilized temperature per point of the best feasible evaluation [°C].
        max_temperature_c:
          type: array
          items:
            type: number
          description: Temperature limit per point [°C].
        multipliers:
          type: array
          items:
            type: number
          description: Multipliers λ of the augmented Lagrangian (empty for the other methods).
        penalties:
          type: array
          items:
            type: number
          description: Penalties σ per point.
        outer_iteration:
          type: integer
        trust_radius:
          type: [number, "null"]
          description: Trust-region radius of the running strategy [-]; NEWUOA's in units of the box half-width, the model strategy's in units of the box width.
        message:
          type: [string, "null"]
          description: A sentence for the operator when something needs attention.
        limited_by:
          type: array
          description: Per motion, what keeps it from running faster at the last completed evaluation (empty before one).
          items:
            $ref: "#/components/schemas/MotionBinding"
        best_limited_by:
          type: array
          description: Per motion, what keeps it from running faster at the best feasible evaluation (empty before one).
          items:
            $ref: "#/components/schemas/MotionBinding"
        candidate_cycle_time_s:
          type: [number, "null"]
          description: Fastest cycle time screened within the limits but not yet confirmed by fresh cycles [s].
        thermal_noise:
          $ref: "#/components/schemas/ThermalNoise"
        guard:
          description: The live guard while a motor temperature reading holds the session on its safest known cycle; null otherwise.
          oneOf:
            - $ref: "#/components/schemas/GuardStatus"
            - type: "null"
        guard_cycles:
          type: integer
          description: Cycles handed out by the live guard so far.
        strategy:
          $ref: "#/components/schemas/SessionStrategy"
          description: The upper-level strategy running now; `derivative_free` once the model strategy handed over (the message says why).
        improving_cycles:
          type: integer
          description: Cycles of start, retreat and optimizer points that became the fastest cycle screened within the limits.
        exploring_cycles:
          type: integer
          description: Cycles of start, retreat and optimizer points that did not (the rest are the nominal's, confirmations and the guard's).
    ThermalNoise:
      type: object
      description: The noise of one cycle's predicted stabilized temperature, as the session knows it.
      required: [source, degrees_of_freedom, relative, told_k]
      properties:
        source:
          type: string
          enum: [told, learnt, unknown]
        degrees_of_freedom:
          type: integer
          description: Degrees of freedom of the learnt figure, Σ(n − 1) over groups of repeated cycles.
        relative:
          type: array
          description: Learnt σ per point as a fraction of the duty part of the rise, T − T_amb − γ [-]; empty when told.
          items:
            type: number
        told_k:
          type: array
          description: Told σ per point [K]; empty when learnt.
          items:
            type: number
    GuardStatus:
      type: object
      required: [since_cycle, readings_c, guard_c, safe_evaluation]
      properties:
        since_cycle:
          type: integer
          description: Cycle whose reading went above the guard.
        readings_c:
          type: [array, "null"]
          description: Last readings per point [°C]; null when the last measurement carried none.
          items:
            type: number
        guard_c:
          type: array
          items:
            type: number
        safe_evaluation:
          type: integer
          description: Evaluation whose cycle is handed out meanwhile.
    MotionBinding:
      type: object
      description: |
        What keeps one motion from running faster. `binding` is the first of its settings'
        bindings in the order thermal point, joint limit, user bound; `settings` gives each
        BANG-zero-BANG setting's own (absent for spline motions). A thermal point binds within
        2 % of its headroom of its limit, a scale within 1 % of its bound, a joint torque within
        1 % of its limit.
      required: [motion, binding]
      properties:
        motion:
          type: integer
          description: Index of the motion in the task.
        binding:
          $ref: "#/components/schemas/Binding"
        settings:
          type: object
          required: [acceleration, velocity, deceleration]
          properties:
            acceleration:
              $ref: "#/components/schemas/Binding"
            velocity:
              $ref: "#/components/schemas/Binding"
            deceleration:
              $ref: "#/components/schemas/Binding"
    Binding:
      description: |
        What keeps a motion, or one of its settings, from running faster, tagged by `kind`
        (a velocity setting the motion never reaches binds nothing).
      oneOf:
        - $ref: "#/components/schemas/ThermalLimitBinding"
        - $ref: "#/components/schemas/JointLimitBinding"
        - $ref: "#/components/schemas/UserBoundBinding"
        - $ref: "#/components/schemas/NoBinding"
      discriminator:
        propertyName: kind
        mapping:
          thermal_limit: "#/components/schemas/ThermalLimitBinding"
          joint_limit: "#/components/schemas/JointLimitBinding"
          user_bound: "#/components/schemas/UserBoundBinding"
          none: "#/components/schemas/NoBinding"
    ThermalLimitBinding:
      type: object
      description: The predicted stabilized temperature of thermal `point` is at its limit.
      required: [kind, point]
      properties:
        kind: {type: string, const: thermal_limit}
        point: {type: integer, description: "Thermal point, from 0."}
    JointLimitBinding:
      type: object
      description: The controller's `quantity` limit of `joint` is reached.
      required: [kind, quantity, joint]
      properties:
        kind: {type: string, const: joint_limit}
        quantity: {type: string, enum: [velocity, acceleration, deceleration, torque]}
        joint: {type: integer, description: "Joint, from 0."}
    UserBoundBinding:
      type: object
      description: The session's scale `bound` of value `scale` is reached.
      required: [kind, bound, scale]
      properties:
        kind: {type: string, const: user_bound}
        bound: {type: string, enum: [min_scale, max_scale]}
        scale: {type: number, description: "Its value, a multiple of the nominal setting [-]."}
    NoBinding:
      type: object
      description: Nothing binds; the motion could still run faster.
      required: [kind]
      properties:
        kind: {type: string, const: none}
    SessionSummary:
      type: object
      required: [session_id, cell_id, task_id, generator, state, stop_reason, cycles_used, created_at, updated_at]
      properties:
        session_id:
          type: integer
          format: int64
        cell_id:
          type: integer
          format: int64
        task_id:
          type: integer
          format: int64
        generator:
          type: string
          enum: [bang_zero_bang, spline]
        state:
          $ref: "#/components/schemas/SessionState"
        stop_reason:
          oneOf:
            - $ref: "#/components/schemas/StopReason"
            - type: "null"
        cycles_used:
          type: integer
        nominal_cycle_time_s:
          type: [number, "null"]
        best_cycle_time_s:
          type: [number, "null"]
        gain:
          type: [number, "null"]
        created_at:
          $ref: "#/components/schemas/Timestamp"
        updated_at:
          $ref: "#/components/schemas/Timestamp"
    SessionList:
      type: object
      required: [sessions]
      properties:
        sessions:
          type: array
          items:
            $ref: "#/components/schemas/SessionSummary"
    CycleRequest:
      type: object
      description: The cycle the cell must run; its measurement must carry `cycle`.
      required: [cycle, evaluation, sample, purpose, parameters, motions, predicted_cycle_time_s]
      properties:
        cycle:
          type: integer
          minimum: 1
          description: Cycle number k.
        evaluation:
          type: integer
          description: Evaluation (history row) this cycle belongs to.
        sample:
          type: integer
          description: Which of the evaluation's repeated cycles this is, from 0.
        purpose:
          $ref: "#/components/schemas/CyclePurpose"
        parameters:
          type: array
          items:
            type: number
          description: Multiples of nominal (a, v, d per motion) or scaled thermal budgets (one per motion) [-].
        motions:
          type: array
          items:
            $ref: "#/components/schemas/CycleMotion"
        predicted_cycle_time_s:
          type: number
          description: Model-predicted cycle time, without unmodelled waits [s].
    CyclePurpose:
      type: string
      enum: [nominal, start, retreat, optimize, confirm, guard]
    CycleMotion:
      type: object
      required: [motion, start, end, dwell_s, duration_s, law, settings]
      properties:
        motion:
          type: integer
          description: Index of the motion in the task.
        start:
          type: array
          items:
            type: number
          description: Joint positions at the start [rad].
        end:
          type: array
          items:
            type: number
          description: Joint positions at the end [rad].
        dwell_s:
          type: number
          description: Dwell at the end, from the task [s].
        duration_s:
          type: number
          description: Duration of the motion predicted by the model [s].
        law:
          $ref: "#/components/schemas/TimeLaw"
        settings:
          $ref: "#/components/schemas/MotionSettings"
        samples:
          $ref: "#/components/schemas/JointSamples"
    JointSamples:
      type: object
      description: |
        Joint positions and velocities of a motion every `period_s` from its start, the last
        sample at its end, whatever the law: present only when `next` is asked for them with
        `sample_period_s`.
      required: [period_s, time_s, position, velocity]
      properties:
        period_s:
          type: number
          description: Sample period [s].
        time_s:
          type: array
          items: {type: number}
          description: Sample times from the start of the motion [s].
        position:
          type: array
          description: position[axis][sample] [rad].
          items:
            type: array
            items: {type: number}
        velocity:
          type: array
          description: velocity[axis][sample] [rad/s].
          items:
            type: array
            items: {type: number}
    MotionSettings:
      description: What the controller runs, tagged by `kind`.
      oneOf:
        - $ref: "#/components/schemas/BangZeroBangMotionSettings"
        - $ref: "#/components/schemas/SplineMotionSettings"
        - $ref: "#/components/schemas/ConvexMotionSettings"
      discriminator:
        propertyName: kind
        mapping:
          bang_zero_bang: "#/components/schemas/BangZeroBangMotionSettings"
          spline: "#/components/schemas/SplineMotionSettings"
          convex: "#/components/schemas/ConvexMotionSettings"
    BangZeroBangMotionSettings:
      type: object
      description: A BANG-zero-BANG motion from the controller's own generator.
      required: [kind, percent_of_limits, percent_of_nominal, path, joint]
      properties:
        kind:
          type: string
          const: bang_zero_bang
        percent_of_limits:
          $ref: "#/components/schemas/CyclePercentages"
        percent_of_nominal:
          $ref: "#/components/schemas/CyclePercentages"
        path:
          type: object
          description: The same limits along the path abscissa [1/s, 1/s²].
          required: [velocity, acceleration, deceleration]
          properties:
            velocity:
              type: number
            acceleration:
              type: number
            deceleration:
              type: number
        joint:
          type: object
          description: The same limits per joint [rad/s, rad/s²].
          required: [velocity, acceleration, deceleration]
          properties:
            velocity:
              type: array
              items:
                type: number
            acceleration:
              type: array
              items:
                type: number
            deceleration:
              type: array
              items:
                type: number
    SplineMotionSettings:
      type: object
      description: An optimal spline motion, streamed as samples at the gateway's period.
      required: [kind, budget_k_s, knots, knot_times_s, samples]
      properties:
        kind:
          type: string
          const: spline
        budget_k_s:
          type: number
          description: Thermal budget of the motion [K·s].
        knots:
          type: array
          items:
            type: number
        knot_times_s:
          type: array
          items:
            type: number
        samples:
          type: object
          required: [period_s, time_s, position, velocity]
          properties:
            period_s:
              type: number
            time_s:
              type: array
              items:
                type: number
            position:
              type: array
              description: position[axis][sample] [rad].
              items:
                type: array
                items:
                  type: number
            velocity:
              type: array
              description: velocity[axis][sample] [rad/s].
              items:
                type: array
                items:
                  type: number
    ConvexMotionSettings:
      type: object
      description: |
        A time-optimal motion of the convex generator (constant path acceleration between grid
        abscissae, exact between them), streamed as samples at the gateway's period.
      required: [kind, budget_k_s, abscissae, times_s, samples]
      properties:
        kind:
          type: string
          const: convex
        budget_k_s:
          type: number
          description: Thermal budget of the motion [K·s].
        abscissae:
          type: array
          description: Grid abscissae s_i from 0 to 1 [-].
          items:
            type: number
        times_s:
          type: array
          description: Times at which the grid abscissae are reached, from the motion's start [s].
          items:
            type: number
        samples:
          $ref: "#/components/schemas/JointSamples"
    CyclePercentages:
      type: object
      required: [acceleration_pct, velocity_pct, deceleration_pct]
      properties:
        acceleration_pct:
          type: number
        velocity_pct:
          type: number
        deceleration_pct:
          type: number
    Measurement:
      description: What the gateway measured while running a cycle, tagged by `status`.
      oneOf:
        - $ref: "#/components/schemas/CompletedMeasurement"
        - $ref: "#/components/schemas/AbortedMeasurement"
      discriminator:
        propertyName: status
        mapping:
          completed: "#/components/schemas/CompletedMeasurement"
          aborted: "#/components/schemas/AbortedMeasurement"
    CompletedMeasurement:
      type: object
      additionalProperties: false
      required: [status, cycle, cycle_time_s, duty]
      properties:
        status:
          type: string
          const: completed
        cycle:
          type: integer
          minimum: 1
          description: Cycle number of the request that was run.
        cycle_time_s:
          type: number
          exclusiveMinimum: 0
          maximum: 1.0e6
          description: Measured cycle time, from the start of the first motion to the start of the next cycle, waits included [s].
        duty:
          $ref: "#/components/schemas/MeasuredDuty"
        motor_temperature_c:
          type: [array, "null"]
          description: Motor temperatures read with the cycle, per thermal point [°C]; above the session's guard the session hands out its safest known cycle.
          items:
            type: number
            minimum: -60
            maximum: 400
    AbortedMeasurement:
      type: object
      description: The cycle did not run to its end (safety stop, operator); it counts as a failed evaluation.
      additionalProperties: false
      required: [status, cycle, reason]
      properties:
        status:
          type: string
          const: aborted
        cycle:
          type: integer
          minimum: 1
        reason:
          type: string
          maxLength: 1000
          description: Why, in the operator's words; at most 1000 characters.
        motor_temperature_c:
          type: [array, "null"]
          description: Motor temperatures read with the cycle, per thermal point [°C]; above the session's guard the session hands out its safest known cycle.
          items:
            type: number
            minimum: -60
            maximum: 400
    MeasuredDuty:
      description: |
        Torques and velocities over the whole cycle, tagged by `kind`: from the start of the
        first motion to the start of the next cycle, dwells and PLC waits included. During a
        dwell the motors still hold the arm against gravity: the torque then is the holding
        torque (large on a shoulder axis), the velocity 0, and both belong in the means, since
        the stabilized temperature of eq. (1) is driven by the mean over the cycle period.
      oneOf:
        - $ref: "#/components/schemas/TracesDuty"
        - $ref: "#/components/schemas/MeanSquaresDuty"
      discriminator:
        propertyName: kind
        mapping:
          traces: "#/components/schemas/TracesDuty"
          mean_squares: "#/components/schemas/MeanSquaresDuty"
    TracesDuty:
      type: object
      description: Raw traces covering the cycle (span within 2 % of cycle_time_s).
      additionalProperties: false
      required: [kind, timestamps, torque, velocity]
      properties:
        kind:
          type: string
          const: traces
        timestamps:
          type: array
          minItems: 2
          description: Sample times, strictly increasing [s].
          items:
            type: number
        torque:
          type: array
          description: torque[axis][sample], one row per axis, as long as timestamps [N·m].
          items:
            type: array
            items:
              type: number
        velocity:
          type: array
          description: velocity[axis][sample] [rad/s].
          items:
            type: array
            items:
              type: number
    MeanSquaresDuty:
      type: object
      additionalProperties: false
      required: [kind, mean_sq_torque, mean_sq_velocity]
      properties:
        kind:
          type: string
          const: mean_squares
        mean_sq_torque:
          type: array
          description: |
            Mean over the whole cycle (dwells and waits included, with the holding torque while
            at rest) of the squared torque, (1/t_c)·∫Γ_k² dt per axis [N²·m²].
          items:
            type: number
            minimum: 0
            maximum: 1.0e12
        mean_sq_velocity:
          type: array
          description: |
            Mean over the whole cycle of the squared velocity, (1/t_c)·∫q̇_k² dt per axis
            (0 while at rest) [rad²/s²].
          items:
            type: number
            minimum: 0
            maximum: 1.0e12
    MeasurementOutcome:
      type: object
      required: [cycle, evaluation, measured, evaluation_complete, state, next_cycle]
      properties:
        cycle:
          type: integer
        evaluation:
          type: integer
        measured:
          description: The thermal evaluation of the cycle; null for an aborted cycle.
          oneOf:
            - $ref: "#/components/schemas/CycleEvaluation"
            - type: "null"
        evaluation_complete:
          type: boolean
          description: Whether this cycle completed its evaluation.
        state:
          $ref: "#/components/schemas/OptimizerState"
          description: The optimizer's state after the cycle.
        next_cycle:
          type: [integer, "null"]
          description: The next cycle to run; null once the session has ended.
    CycleEvaluation:
      type: object
      required: [cycle_time_s, mean_sq_torque, mean_sq_velocity, predicted_temperature_c, constraint_k_s, constraints]
      properties:
        cycle_time_s:
          type: number
        mean_sq_torque:
          type: array
          items:
            type: number
        mean_sq_velocity:
          type: array
          items:
            type: number
        predicted_temperature_c:
          type: array
          description: Predicted stabilized temperature per point [°C].
          items:
            type: number
        constraint_k_s:
          type: array
          description: Thermal constraint per point, ∫(AΓ² + Bq̇²)dt − (T_max − γ − T_amb)·t_c [K·s].
          items:
            type: number
        constraints:
          type: array
          description: The same scaled, (T_pred − T_max)/(T_max − γ − T_amb) [-].
          items:
            type: number
    SessionHistory:
      type: object
      required: [session_id, history, measurements]
      properties:
        session_id:
          type: integer
          format: int64
        history:
          type: array
          items:
            $ref: "#/components/schemas/HistoryRow"
        measurements:
          type: array
          description: Who posted each measured cycle, and when, in cycle order.
          items:
            $ref: "#/components/schemas/MeasurementOrigin"
    HistoryRow:
      type: object
      required: [evaluation, purpose, parameters, cycles, constraints, predicted_temperature_c, feasible, failed]
      properties:
        evaluation:
          type: integer
        purpose:
          $ref: "#/components/schemas/CyclePurpose"
        parameters:
          type: array
          items:
            type: number
        cycles:
          type: array
          description: Cycle numbers measured for this evaluation, aborted ones included.
          items:
            type: integer
        cycle_time_s:
          type: [number, "null"]
          description: Mean measured cycle time [s]; null while incomplete or failed.
        constraints:
          type: array
          items:
            type: number
        predicted_temperature_c:
          type: array
          items:
            type: number
        feasible:
          type: boolean
        failed:
          type: boolean
        generation_error:
          type: [string, "null"]
        outer_iteration:
          type: [integer, "null"]
        upper_bound_c:
          type: array
          description: Upper bound of the mean stabilized temperature per point the evaluation was judged on [°C] (the confirmation bound for nominal and confirmation rows, the screening bound otherwise).
          items:
            type: number
        confirms:
          type: [integer, "null"]
          description: For a confirmation row, the evaluation it repeats.
        confirmed:
          type: [boolean, "null"]
          description: Whether fresh cycles confirmed the cycle within the limits; null when not tried.
    SessionProfiles:
      type: object
      required: [session_id, samples, velocity_limit, torque_limit, current, best]
      properties:
        session_id:
          type: integer
        samples:
          type: integer
          description: Evenly spread samples per motion (breakpoints come on top).
        velocity_limit:
          type: array
          description: Joint speed limit per axis [rad/s].
          items:
            type: number
        torque_limit:
          type: array
          description: Joint torque limit per axis [N·m].
          items:
            type: number
        current:
          description: The pending cycle; null once the session has ended.
          oneOf:
            - $ref: "#/components/schemas/CycleTrace"
            - type: "null"
        best:
          description: The best cycle measured within the temperature limits; null before any.
          oneOf:
            - $ref: "#/components/schemas/CycleTrace"
            - type: "null"
    CycleTrace:
      type: object
      required: [evaluation, cycle, motions]
      properties:
        evaluation:
          type: integer
          description: Evaluation (history row) the cycle belongs to.
        cycle:
          type: [integer, "null"]
          description: Cycle number of the pending cycle; null for the best cycle.
        motions:
          type: array
          items:
            $ref: "#/components/schemas/MotionTrace"
    MotionTrace:
      type: object
      required: [motion, duration_s, time_s, velocity, torque, peak_velocity, peak_torque, rms_torque]
      properties:
        motion:
          type: integer
          description: Index of the motion in the task.
        duration_s:
          type: number
          description: Duration of the motion [s].
        time_s:
          type: array
          description: Sample times from the start of the motion, increasing [s].
          items:
            type: number
        velocity:
          type: array
          description: Joint velocities, velocity[axis][sample] [rad/s].
          items:
            type: array
            items:
              type: number
        torque:
          type: array
          description: Joint torques of eq. (37), torque[axis][sample] [N·m].
          items:
            type: array
            items:
              type: number
        peak_velocity:
          type: array
          description: Peak |q̇| per axis [rad/s].
          items:
            type: number
        peak_torque:
          type: array
          description: Peak |Γ| per axis [N·m].
          items:
            type: number
        rms_torque:
          type: array
          description: Root mean square torque per axis, √(∫Γ²dt / duration) [N·m].
          items:
            type: number
    SessionResult:
      type: object
      required: [is_final, evaluation, parameters, cycle_time_s, nominal_cycle_time_s, gain, predicted_temperature_c, max_temperature_c, constraints, motions]
      properties:
        is_final:
          type: boolean
          description: Whether the session has ended; else the best so far.
        evaluation:
          type: integer
        parameters:
          type: array
          items:
            type: number
        cycle_time_s:
          type: number
          description: Mean measured cycle time [s].
        nominal_cycle_time_s:
          type: number
          description: Measured cycle time of the nominal settings [s].
        gain:
          type: number
          description: 1 − cycle_time_s/nominal_cycle_time_s [-].
        predicted_temperature_c:
          type: array
          items:
            type: number
        max_temperature_c:
          type: array
          items:
            type: number
        constraints:
          type: array
          items:
            type: number
        motions:
          type: array
          items:
            $ref: "#/components/schemas/CycleMotion"
        limited_by:
          type: array
          description: Per motion, what keeps it from running faster.
          items:
            $ref: "#/components/schemas/MotionBinding"
        measurements:
          type: integer
          description: Fresh cycles the result was confirmed on (the nominal's own cycles for the nominal).
        temperature_std_k:
          type: array
          description: Standard deviation of one cycle's predicted temperature per point at the result [K].
          items:
            type: number
        upper_bound_c:
          type: array
          description: Upper confidence bound of the mean stabilized temperature per point [°C], at most T_max.
          items:
            type: number
        confidence:
          type: number
          description: Confidence level of the bound [-].
