// The client of the server's API (docs/openapi.yaml): JSON requests with the bearer token
// of the page, errors as ApiError with the server's `{error, field?, line?}`.
import { readEventStream } from './sse.js';

const tokenKey = 'sbcorla.token';

export class ApiError extends Error {
  constructor(status, body) {
    const where = [body?.field && `field ${body.field}`, body?.line && `line ${body.line}`].filter(Boolean);
    super(`${status}: ${body?.error ?? 'request failed'}${where.length ? ` (${where.join(', ')})` : ''}`);
    this.status = status;
    this.body = body;
  }
}

export function getToken() {
  return sessionStorage.getItem(tokenKey) ?? '';
}

export function setToken(token) {
  if (token) sessionStorage.setItem(tokenKey, token);
  else sessionStorage.removeItem(tokenKey);
}

function headers(extra = {}) {
  const h = { ...extra };
  const token = getToken();
  if (token) h.Authorization = `Bearer ${token}`;
  return h;
}

async function request(method, path, body, contentType = 'application/json') {
  const init = { method, headers: headers({ Accept: 'application/json' }) };
  if (body !== undefined) {
    init.headers['Content-Type'] = contentType;
    init.body = typeof body === 'string' ? body : JSON.stringify(body);
  }
  const response = await fetch(path, init);
  const text = await response.text();
  let value = null;
  if (text) {
    try {
      value = JSON.parse(text);
    } catch {
      value = { error: text };
    }
  }
  if (!response.ok) throw new ApiError(response.status, value);
  return value;
}

export const api = {
  get: (path) => request('GET', path),
  post: (path, body, contentType) => request('POST', path, body, contentType),
  del: (path) => request('DELETE', path),

  health: () => request('GET', '/api/health'),
  solvers: () => request('GET', '/api/solvers'),
  applications: () => request('GET', '/api/applications'),
  repositories: () => request('GET', '/api/repositories'),
  problems: () => request('GET', '/api/problems'),
  problem: (id) => request('GET', `/api/problems/${encodeURIComponent(id)}`),
  // A combined file's text, or {team, task} texts.
  postProblem: (files) =>
    typeof files === 'string'
      ? request('POST', '/api/problems', files, 'application/yaml')
      : request('POST', '/api/problems', files),
  generate: (application, robots, seed) => request('POST', '/api/problems/generate', { application, robots, seed }),
  startJob: (job) => request('POST', '/api/jobs', job),
  job: (id) => request('GET', `/api/jobs/${encodeURIComponent(id)}`),
  cancelJob: (id) => request('POST', `/api/jobs/${encodeURIComponent(id)}/cancel`),
  solution: (id) => request('GET', `/api/jobs/${encodeURIComponent(id)}/solution`),
  check: (problem, solution) => request('POST', '/api/check', { problem, solution }),
  openSession: (body) => request('POST', '/api/sessions', body),
  session: (id) => request('GET', `/api/sessions/${encodeURIComponent(id)}`),
  closeSession: (id) => request('DELETE', `/api/sessions/${encodeURIComponent(id)}`),
  // One event object, or several as JSON lines (a string).
  postEvents: (id, events) =>
    typeof events === 'string'
      ? request('POST', `/api/sessions/${encodeURIComponent(id)}/events`, events, 'application/x-ndjson')
      : request('POST', `/api/sessions/${encodeURIComponent(id)}/events`, events),

  // Streams a text/event-stream: onEvent(name, data) per event; resolves when the stream
  // closes (or `signal` aborts it).
  async stream(path, onEvent, signal) {
    const response = await fetch(path, { headers: headers({ Accept: 'text/event-stream' }), signal });
    if (!response.ok) {
      let body = null;
      try {
        body = await response.json();
      } catch {
        // no JSON body
      }
      throw new ApiError(response.status, body);
    }
    await readEventStream(response, onEvent, signal);
  },
};
