// Small DOM helpers.

export const $ = (selector, root = document) => root.querySelector(selector);

// el('li', {class: 'x', dataset: {testid: 'y'}}, 'text', child, ...)
export function el(tag, attrs = {}, ...children) {
  const node = document.createElement(tag);
  for (const [key, value] of Object.entries(attrs)) {
    if (value === undefined || value === null || value === false) continue;
    if (key === 'class') node.className = value;
    else if (key === 'dataset') Object.assign(node.dataset, value);
    else if (key.startsWith('on')) node.addEventListener(key.slice(2), value);
    else node.setAttribute(key, value === true ? '' : value);
  }
  for (const child of children.flat()) {
    if (child === undefined || child === null || child === false) continue;
    node.append(child instanceof Node ? child : String(child));
  }
  return node;
}

export function setText(selector, text) {
  const node = typeof selector === 'string' ? $(selector) : selector;
  if (node) node.textContent = text;
}

// Shows a message in the status line of a panel (kind: info, error).
export function say(selector, text, kind = 'info') {
  const node = typeof selector === 'string' ? $(selector) : selector;
  if (!node) return;
  node.textContent = text;
  node.dataset.kind = kind;
}

export function fmtNumber(value, digits = 4) {
  if (value === null || value === undefined || Number.isNaN(value)) return '–';
  return Number.isInteger(value) ? String(value) : String(Number(value.toFixed(digits)));
}

// Reads a File as text.
export function readFile(file) {
  return file.text();
}
