// The server's JSON endpoints; failures come back as { ok: false, message }.
export async function getJson(path) {
  const r = await fetch(path);
  return r.json();
}

export async function postJson(path, body) {
  try {
    const r = await fetch(path, {
      method: 'POST',
      headers: { 'Content-Type': 'application/json' },
      body: JSON.stringify(body),
    });
    return await r.json();
  } catch (e) {
    return { ok: false, message: `no answer from the server: ${e}` };
  }
}

// A body sent as it is (a file the user chose): the server, not the page, reads it.
export async function postText(path, text) {
  try {
    const r = await fetch(path, { method: 'POST', headers: { 'Content-Type': 'application/json' }, body: text });
    return await r.json();
  } catch (e) {
    return { ok: false, message: `no answer from the server: ${e}` };
  }
}

export function download(name, text, type = 'text/csv') {
  const a = document.createElement('a');
  a.href = URL.createObjectURL(new Blob([text], { type }));
  a.download = name;
  document.body.appendChild(a);
  a.click();
  a.remove();
}
