openapi: 3.0.3
info:
  title: sbcorla planning server
  version: "1"
  description: |
    `sbcorla serve` (docs/server.md): problems, solve jobs with progress as Server-Sent
    Events, online sessions, the learned repositories the server was started with, and the
    validator. Every body is JSON unless said otherwise. Every error is a JSON object
    `{"error": MESSAGE, "field"?: NAME, "line"?: N}` with a 4xx status (5xx only for a fault of
    the server). When the server was started with a token, every request but `GET /` and the
    page's assets needs `Authorization: Bearer TOKEN` (401 without).
    The test `test_server_openapi` compares the paths and methods below with the routes the
    server registers.
servers:
  - url: http://127.0.0.1:8080
components:
  securitySchemes:
    bearer: {type: http, scheme: bearer}
  schemas:
    Error:
      type: object
      required: [error]
      properties:
        error: {type: string}
        field: {type: string, description: the field of the request that is wrong}
        line: {type: integer, description: the line of a YAML or JSON text that is wrong}
    ProblemSummary:
      type: object
      properties:
        id: {type: string, example: p1}
        source: {type: string, description: "where it came from: upload, or generate A-25 seed 1"}
        robots: {type: array, items: {type: object, properties: {id: {type: string}, sensors: {type: array, items: {type: string}}}}}
        sensors: {type: integer}
        schemas: {type: array, items: {type: object, properties: {name: {type: string}, kind: {type: string}}}}
        requires: {type: array, items: {type: string}}
        team_yaml: {type: string, description: "only from GET /api/problems/{id}"}
        task_yaml: {type: string, description: "only from GET /api/problems/{id}"}
    ProblemRef:
      description: a problem posted before (its id), or one given in the request
      oneOf:
        - {type: string, description: a problem id}
        - type: object
          properties:
            team: {type: string, description: a team file's (or combined file's) YAML or JSON text}
            task: {type: string, description: a task file's text (omit for a combined file)}
    JobRequest:
      type: object
      required: [problem]
      properties:
        problem: {$ref: "#/components/schemas/ProblemRef"}
        algorithm: {type: string, default: hybrid, description: "any of GET /api/solvers"}
        parameters: {type: object, description: "the solver's parameters by key (NAME.KEY for a portfolio member)"}
        time_limit: {type: number, default: 10, description: "seconds, at most the server's --max-time-limit"}
        memory_limit_mb: {type: number}
        repository: {type: string, description: "the name of one of the server's repositories (GET /api/repositories)"}
    Job:
      type: object
      properties:
        id: {type: string, example: j1}
        state: {type: string, enum: [queued, running, done, cancelled, failed]}
        problem: {type: string}
        algorithm: {type: string}
        time_limit: {type: number}
        robots: {type: integer}
        assigned: {type: integer, description: robots served by the best so far}
        cost: {type: number, nullable: true}
        status: {type: string, description: "the search's: optimal, feasible, infeasible, timeout (when ended)"}
        valid: {type: boolean, description: "the validator's verdict on the final solution (when ended)"}
        summary: {type: string}
        warnings: {type: array, items: {type: string}}
        error: {type: string, description: when failed}
        stats: {type: object, description: the solution file's stats (when ended)}
        submitted_s: {type: number}
        started_s: {type: number, nullable: true}
        ended_s: {type: number, nullable: true}
    ProgressEvent:
      type: object
      description: "SSE `event: progress`"
      properties:
        elapsed_s: {type: number}
        iterations: {type: integer}
        improved: {type: boolean}
        cost: {type: number, nullable: true}
        assigned: {type: integer}
        robots: {type: integer}
        source: {type: string, description: the portfolio member that found it}
    Solution:
      type: object
      description: a solution file (docs/model.md section 4)
    Violation:
      type: object
      properties:
        rule: {type: string}
        message: {type: string}
    CheckReport:
      type: object
      properties:
        valid: {type: boolean}
        violations: {type: array, items: {$ref: "#/components/schemas/Violation"}}
        assigned: {type: array, items: {type: string}}
        complete: {type: boolean}
        cost: {type: number}
        success_probability: {type: number}
    Session:
      type: object
      properties:
        id: {type: string, example: s1}
        problem: {type: string}
        version: {type: integer, description: the current plan's version}
        events_posted: {type: integer, description: the event lines posted so far}
        outputs: {type: array, description: "every object the session wrote, in order, as `sbcorla online` writes them (docs/online.md): plans (`type: plan`, with `version`, `cause`, `change`, `solution`), `unchanged`, and errors (`type: error`, with `line`: the event line refused, counted over the session)", items: {type: object}}
        events: {type: array, description: "the event lines posted, in order: `[{line, text}]` (the last 1,000)", items: {type: object}}
        closed: {type: boolean}
security:
  - {}
  - bearer: []
paths:
  /:
    get:
      summary: The web page (docs/server.md)
      security: []
      responses:
        "200": {description: the page, content: {text/html: {}}}
  /assets/{file}:
    get:
      summary: The page's scripts and styles
      security: []
      parameters: [{name: file, in: path, required: true, schema: {type: string}}]
      responses:
        "200": {description: the file}
        "404": {description: no such file, content: {application/json: {schema: {$ref: "#/components/schemas/Error"}}}}
  /api/health:
    get:
      summary: Liveness and load
      responses:
        "200":
          description: "`{status: ok, version, jobs: {queued, running, limit}, sessions}`"
          content: {application/json: {}}
  /api/solvers:
    get:
      summary: Every registered solver with its parameters and capabilities
      responses:
        "200": {description: "`[{name, summary, store, capabilities, parameters: [{key, default, help}]}]`", content: {application/json: {}}}
  /api/applications:
    get:
      summary: The four generated applications A-D
      responses:
        "200": {description: "`[{key, name, description, min_robots}]`", content: {application/json: {}}}
  /api/problems:
    get:
      summary: The problems held (the most recent first)
      responses:
        "200": {description: "`[ProblemSummary]` without the texts", content: {application/json: {}}}
    post:
      summary: Posts a problem
      description: |
        The body is a combined problem file (YAML, or JSON, which is YAML), or a JSON object
        `{"team": TEXT, "task": TEXT}` holding the two files' texts. A file that breaks a
        rule of docs/model.md section 2 gets 400 with the line.
      requestBody:
        content:
          application/yaml: {}
          application/json: {}
      responses:
        "201": {description: created, content: {application/json: {schema: {$ref: "#/components/schemas/ProblemSummary"}}}}
        "400": {description: bad problem, content: {application/json: {schema: {$ref: "#/components/schemas/Error"}}}}
        "413": {description: body too large}
  /api/problems/generate:
    post:
      summary: Generates a team of application A-D (sbcorla generate)
      requestBody:
        content:
          application/json:
            schema:
              type: object
              required: [application, robots]
              properties:
                application: {type: string, example: A}
                robots: {type: integer, example: 25}
                seed: {type: integer, default: 1}
      responses:
        "201": {description: created, content: {application/json: {schema: {$ref: "#/components/schemas/ProblemSummary"}}}}
        "400": {description: bad request, content: {application/json: {schema: {$ref: "#/components/schemas/Error"}}}}
  /api/problems/{id}:
    get:
      summary: One problem, with its team and task as YAML
      parameters: [{name: id, in: path, required: true, schema: {type: string}}]
      responses:
        "200": {description: the problem, content: {application/json: {schema: {$ref: "#/components/schemas/ProblemSummary"}}}}
        "404": {description: no such problem}
  /api/jobs:
    get:
      summary: The jobs held (queued, running, and the most recent ended ones)
      responses:
        "200": {description: "`[Job]`", content: {application/json: {}}}
    post:
      summary: Starts a solve job, or queues it when the server runs its limit of jobs
      requestBody:
        content:
          application/json: {schema: {$ref: "#/components/schemas/JobRequest"}}
      responses:
        "202": {description: accepted, content: {application/json: {schema: {$ref: "#/components/schemas/Job"}}}}
        "400": {description: bad request (the field named), content: {application/json: {schema: {$ref: "#/components/schemas/Error"}}}}
        "503": {description: the queue is full}
  /api/jobs/{id}:
    get:
      summary: A job's state and figures
      parameters: [{name: id, in: path, required: true, schema: {type: string}}]
      responses:
        "200": {description: the job, content: {application/json: {schema: {$ref: "#/components/schemas/Job"}}}}
        "404": {description: no such job}
  /api/jobs/{id}/solution:
    get:
      summary: "The job's solution: its final one once ended (validated), else 409"
      parameters: [{name: id, in: path, required: true, schema: {type: string}}]
      responses:
        "200": {description: the solution file, content: {application/json: {schema: {$ref: "#/components/schemas/Solution"}}}}
        "404": {description: no such job}
        "409": {description: not ended yet, or ended without a solution (cancelled while queued, failed)}
  /api/jobs/{id}/events:
    get:
      summary: The job's progress as Server-Sent Events
      description: |
        From the start: `event: state` (data: the Job) when it is queued and when it starts,
        `event: progress` (data: a ProgressEvent) for each improvement and for the periodic
        reports of the solvers that make them (at most 10 a second), and once it has ended
        `event: end` (data: the Job); then the stream closes. A comment line is sent every
        second to a client that waits.
      parameters: [{name: id, in: path, required: true, schema: {type: string}}]
      responses:
        "200": {description: the stream, content: {text/event-stream: {}}}
        "404": {description: no such job}
        "503": {description: too many open streams}
  /api/jobs/{id}/cancel:
    post:
      summary: Cancels a job; a running one stops and ends with its best valid solution
      parameters: [{name: id, in: path, required: true, schema: {type: string}}]
      responses:
        "202": {description: the job (its state may still be running for a moment), content: {application/json: {schema: {$ref: "#/components/schemas/Job"}}}}
        "404": {description: no such job}
  /api/sessions:
    get:
      summary: The online sessions open
      responses:
        "200": {description: "`[{id, problem, version, closed}]`", content: {application/json: {}}}
    post:
      summary: Opens an online session (sbcorla online) on a problem
      requestBody:
        content:
          application/json:
            schema:
              type: object
              required: [problem]
              properties:
                problem: {$ref: "#/components/schemas/ProblemRef"}
                improve_seconds: {type: number, default: 1}
                repository: {type: string}
                parameters: {type: object, description: "the session's parameters (sbcorla params online)"}
      responses:
        "201": {description: "the session, with its first plan", content: {application/json: {schema: {$ref: "#/components/schemas/Session"}}}}
        "400": {description: bad request, content: {application/json: {schema: {$ref: "#/components/schemas/Error"}}}}
  /api/sessions/{id}:
    get:
      summary: A session's events and outputs
      parameters: [{name: id, in: path, required: true, schema: {type: string}}]
      responses:
        "200": {description: the session, content: {application/json: {schema: {$ref: "#/components/schemas/Session"}}}}
        "404": {description: no such session}
    delete:
      summary: Closes a session (its learning saved to its repository)
      parameters: [{name: id, in: path, required: true, schema: {type: string}}]
      responses:
        "200": {description: the session as it ended, content: {application/json: {schema: {$ref: "#/components/schemas/Session"}}}}
        "404": {description: no such session}
  /api/sessions/{id}/events:
    post:
      summary: Posts events, one JSON object or several as JSON lines (docs/online.md)
      description: |
        Each line is applied in turn; the answer lists what each line gave (a plan,
        `unchanged`, or an error naming the line: the session goes on). Improvements that
        follow arrive on the stream.
      parameters: [{name: id, in: path, required: true, schema: {type: string}}]
      requestBody:
        content:
          application/json: {}
          application/x-ndjson: {}
      responses:
        "200": {description: "`{outputs: [...]}`", content: {application/json: {}}}
        "404": {description: no such session}
        "409": {description: the session is closed}
  /api/sessions/{id}/stream:
    get:
      summary: "A session's outputs as Server-Sent Events (`event: plan`, `unchanged`, `error`), from the first"
      parameters: [{name: id, in: path, required: true, schema: {type: string}}]
      responses:
        "200": {description: the stream, content: {text/event-stream: {}}}
        "404": {description: no such session}
        "503": {description: too many open streams}
  /api/repositories:
    get:
      summary: The repositories the server was started with (--repo), with their counts
      responses:
        "200": {description: "`[{name, location, exists, chunks, coalitions}]` (passwords hidden)", content: {application/json: {}}}
  /api/repositories/{name}/chunks:
    get:
      summary: Lists a repository's chunks (sbcorla chunks list)
      parameters:
        - {name: name, in: path, required: true, schema: {type: string}}
        - {name: limit, in: query, schema: {type: integer, default: 1000}}
      responses:
        "200": {description: "`{total, chunks: [{index, output, receiver_type, cost, schemas, robots, helper_types, harvested, used, trials, successes}]}`", content: {application/json: {}}}
        "404": {description: no such repository}
  /api/repositories/{name}/chunks/{index}:
    get:
      summary: One chunk (sbcorla chunks show)
      parameters:
        - {name: name, in: path, required: true, schema: {type: string}}
        - {name: index, in: path, required: true, schema: {type: integer}, description: "the chunk's place in the list, from 0"}
      responses:
        "200": {description: the chunk, content: {application/json: {}}}
        "404": {description: no such repository or chunk}
  /api/repositories/{name}/harvest:
    post:
      summary: Harvests a valid solution's chunks into the repository (sbcorla chunks harvest)
      parameters: [{name: name, in: path, required: true, schema: {type: string}}]
      requestBody:
        content:
          application/json:
            schema:
              type: object
              required: [problem, solution]
              properties:
                problem: {$ref: "#/components/schemas/ProblemRef"}
                solution: {$ref: "#/components/schemas/Solution"}
      responses:
        "200": {description: "`{harvested, added}`", content: {application/json: {}}}
        "400": {description: bad request, or a solution that is not valid (the validator's messages)}
        "404": {description: no such repository}
  /api/repositories/{name}/export:
    get:
      summary: The repository's chunks as the exchange format (sbcorla chunks export)
      parameters:
        - {name: name, in: path, required: true, schema: {type: string}}
        - {name: format, in: query, schema: {type: string, enum: [json, text], default: json}}
      responses:
        "200": {description: "sbcorla-chunks/1 JSON, or Figure 4.2's text"}
        "404": {description: no such repository}
  /api/check:
    post:
      summary: Validates a solution against a problem (sbcorla check)
      requestBody:
        content:
          application/json:
            schema:
              type: object
              required: [problem, solution]
              properties:
                problem: {$ref: "#/components/schemas/ProblemRef"}
                solution: {$ref: "#/components/schemas/Solution"}
      responses:
        "200": {description: "the verdict (also when invalid)", content: {application/json: {schema: {$ref: "#/components/schemas/CheckReport"}}}}
        "400": {description: "a malformed solution file (the line)", content: {application/json: {schema: {$ref: "#/components/schemas/Error"}}}}
