// The REST API and its Server-Sent Events, as the page uses them.

export class ApiError extends Error {
  constructor(status, code, message, field) {
    super(message);
    this.status = status;
    this.code = code;
    this.field = field;
  }
}

// A server started with --token wants it on every request (reads too, unless --public-read).
// The page asks for it once, at the first 401, and keeps it for the tab (sessionStorage).
const TOKEN_KEY = 'rulelab.token';
const token = () => sessionStorage.getItem(TOKEN_KEY) || '';
function authHeaders() {
  return token() ? { Authorization: `Bearer ${token()}` } : {};
}
// True when the user gave a (new) token to retry with.
function askForToken() {
  const given = window.prompt('This rulelab server needs its access token:', '');
  if (!given) return false;
  sessionStorage.setItem(TOKEN_KEY, given.trim());
  return true;
}

async function request(method, path, body, retried = false) {
  const used = token();
  const init = { method, headers: authHeaders() };
  if (body !== undefined) {
    init.headers['Content-Type'] = 'application/json';
    init.body = JSON.stringify(body);
  } else if (method === 'POST') {
    init.body = '';
  }
  let res;
  try {
    res = await fetch(path, init);
  } catch (e) {
    throw new ApiError(0, 'unreachable', 'The server cannot be reached.', null);
  }
  // Requests made together all fail at first: the first to come back asks, the others retry
  // with what it was given.
  if (res.status === 401 && !retried && (token() !== used || askForToken())) return request(method, path, body, true);
  const type = res.headers.get('Content-Type') || '';
  if (!res.ok) {
    if (type.startsWith('application/json')) {
      const err = (await res.json()).error || {};
      throw new ApiError(res.status, err.code, err.message || res.statusText, err.field);
    }
    throw new ApiError(res.status, 'http', res.statusText, null);
  }
  if (res.status === 204) return null;
  if (type.startsWith('application/json')) return res.json();
  return res;
}

export const api = {
  get: (path) => request('GET', path),
  post: (path, body) => request('POST', path, body ?? {}),
  del: (path) => request('DELETE', path),
  patch: (path, body) => request('PATCH', path, body ?? {}),
  async text(path) {
    const res = await request('GET', path);
    return res.text();
  },
};

// An EventSource that reconnects on its own (the browser does) and reports its state.
// `handlers` maps event names to functions of the parsed data; onOpen runs on every
// (re)connection, so the view can reload what it may have missed while the server was down.
export function subscribe(path, handlers, onOpen) {
  // EventSource sends no headers: the token goes in the query (the server takes it there for
  // event streams only).
  const source = new EventSource(token() ? `${path}?access_token=${encodeURIComponent(token())}` : path);
  const status = document.getElementById('connection');
  source.onopen = () => {
    if (status) status.textContent = '';
    onOpen?.();
  };
  source.onerror = () => {
    if (status) status.textContent = 'reconnecting…';
  };
  for (const [name, fn] of Object.entries(handlers)) {
    source.addEventListener(name, (e) => fn(JSON.parse(e.data)));
  }
  // Leaving the view ends the stream and whatever it said about the connection.
  return () => {
    source.close();
    if (status) status.textContent = '';
  };
}

// The session's world picture: a PNG plus the label anchors the server sends in a header.
export async function snapshot(id, { width, height, camera }) {
  let res;
  try {
    res = await fetch(`/api/v1/sessions/${id}/snapshot.png?width=${width}&height=${height}&camera=${camera}`,
      { headers: authHeaders() });
  } catch (e) {
    throw new ApiError(0, 'unreachable', 'The server cannot be reached: the picture is not current.', null);
  }
  if (!res.ok) {
    let message = res.statusText;
    try { message = (await res.json()).error.message; } catch (_) { /* not JSON */ }
    throw new ApiError(res.status, 'snapshot', message, null);
  }
  const labels = JSON.parse(res.headers.get('X-Rulelab-Labels') || '[]');
  return { url: URL.createObjectURL(await res.blob()), labels };
}

export function download(filename, text, type = 'text/plain') {
  const a = document.createElement('a');
  a.href = URL.createObjectURL(new Blob([text], { type }));
  a.download = filename;
  document.body.appendChild(a);
  a.click();
  a.remove();
  setTimeout(() => URL.revokeObjectURL(a.href), 1000);
}

// An error as the page shows it: the server's message, which names the field already
// ("runs: an integer in [1, 200]"); the field is prefixed only to a message that lacks it.
export function errorText(err) {
  const message = err?.message || String(err);
  if (err instanceof ApiError && err.field && !message.startsWith(`${err.field}:`) && !message.startsWith(`${err.field} `)) {
    return `${err.field}: ${message}`;
  }
  return message;
}
