// Parameter backup and restore: the unit's whole parameter set as a JSON file (name,
// address, unit, value of every object; docs/operating-window.md "Backup and restore"),
// and the file written back all or nothing. The server reads the file and checks every
// row before it writes one.
import { download, postText } from './api.js';

export function wireBackup({ backupButton, fileInput, say, reload }) {
  backupButton.onclick = async () => {
    const reply = await fetch('api/parameters/backup');
    const text = await reply.text();
    if (!reply.ok) return say({ ok: false, message: text });
    download('servopneu-parameters.json', text, 'application/json');
    say({ ok: true, message: `backup of ${JSON.parse(text).objects.length} objects downloaded` });
  };
  fileInput.onchange = async () => {
    const file = fileInput.files[0];
    if (!file) return;
    const r = await postText('api/parameters/restore', await file.text());
    fileInput.value = '';  // the same file can be chosen again
    await reload();
    say(r);
  };
}
