// A reader of text/event-stream bodies (fetch + ReadableStream), so that requests can carry
// an Authorization header, which EventSource cannot send.

// Feeds decoded text to `onEvent({event, data, id})` per dispatched event. Returns a function
// that takes the next chunk of text; call it with `null` at the end of the body.
export function eventStreamParser(onEvent) {
  let buffer = '';
  let event = '';
  let data = [];
  let id = '';
  const dispatch = () => {
    if (data.length) onEvent({ event: event || 'message', data: data.join('\n'), id });
    event = '';
    data = [];
  };
  const line = (text) => {
    if (text === '') return dispatch();
    if (text.startsWith(':')) return; // a comment: the server's keep-alive
    const colon = text.indexOf(':');
    const field = colon < 0 ? text : text.slice(0, colon);
    let value = colon < 0 ? '' : text.slice(colon + 1);
    if (value.startsWith(' ')) value = value.slice(1);
    if (field === 'event') event = value;
    else if (field === 'data') data.push(value);
    else if (field === 'id') id = value;
  };
  return (chunk) => {
    if (chunk === null) {
      if (buffer) line(buffer.replace(/\r$/, ''));
      buffer = '';
      dispatch();
      return;
    }
    buffer += chunk;
    let at;
    while ((at = buffer.search(/\r\n|\r|\n/)) >= 0) {
      const text = buffer.slice(0, at);
      const sep = buffer.startsWith('\r\n', at) ? 2 : 1;
      if (sep === 1 && buffer[at] === '\r' && at === buffer.length - 1) break; // maybe \r\n split
      buffer = buffer.slice(at + sep);
      line(text);
    }
  };
}

// Reads a fetch Response's body as an event stream until it ends or `signal` aborts.
// Each event's data is parsed as JSON when it is JSON.
export async function readEventStream(response, onEvent, signal) {
  const reader = response.body.getReader();
  const decoder = new TextDecoder();
  const feed = eventStreamParser((e) => {
    let value = e.data;
    try {
      value = JSON.parse(e.data);
    } catch {
      // not JSON: passed on as text
    }
    onEvent(e.event, value);
  });
  const abort = () => reader.cancel().catch(() => {});
  signal?.addEventListener('abort', abort);
  try {
    for (;;) {
      const { value, done } = await reader.read();
      if (done) break;
      feed(decoder.decode(value, { stream: true }));
    }
    feed(decoder.decode());
    feed(null);
  } finally {
    signal?.removeEventListener('abort', abort);
  }
}
