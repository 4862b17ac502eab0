// The dashboard's router: #/ sessions, #/sessions/<id>, #/experiments, #/experiments/<id>.
import { renderExperiment, renderExperiments } from './experiments.js';
import { renderSession } from './session.js';
import { renderSessions } from './sessions.js';

const view = document.getElementById('view');
let leave = null;

async function route() {
  if (leave) leave();
  leave = null;
  const hash = location.hash || '#/';
  let m;
  for (const a of document.querySelectorAll('[data-nav]')) {
    a.toggleAttribute('aria-current', hash.startsWith('#/experiments') === (a.dataset.nav === 'experiments'));
  }
  try {
    if ((m = hash.match(/^#\/sessions\/([\w-]+)$/))) leave = renderSession(view, m[1]);
    else if ((m = hash.match(/^#\/experiments\/([\w-]+)$/))) leave = renderExperiment(view, m[1]);
    else if (hash.startsWith('#/experiments')) await renderExperiments(view);
    else await renderSessions(view);
  } catch (err) {
    view.textContent = '';
    const p = document.createElement('p');
    p.className = 'error';
    p.setAttribute('role', 'alert');
    p.textContent = err.message || String(err);
    view.append(p);
  }
  view.focus({ preventScroll: true });
}

window.addEventListener('hashchange', route);
route();
