// The dashboard's router: #/ sessions, #/sessions/<id>, #/experiments, #/experiments/<id>.
import { renderExperiment, renderExperiments } from './experiments.js';
import { renderSession } from './session.js';
import { renderSessions, renderCompare } from './sessions.js';
import { setTitle } from './dom.js';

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
    else if ((m = hash.match(/^#\/compare\?ids=([\w,-]+)$/))) leave = renderCompare(view, m[1].split(',').filter(Boolean));
    else if ((m = hash.match(/^#\/experiments\/([\w-]+)$/))) {
      setTitle(`Experiment ${m[1]}`);
      leave = renderExperiment(view, m[1]);
    } else if (hash.startsWith('#/experiments')) {
      setTitle('Experiments');
      await renderExperiments(view);
    } else if (hash === '#/' || hash === '#' || hash === '#/sessions') {
      leave = await renderSessions(view);
    } else {
      setTitle('Page not found');
      view.textContent = '';
      const p = document.createElement('p');
      p.textContent = `There is no page “${hash}”. `;
      const a = document.createElement('a');
      a.href = '#/';
      a.textContent = 'All sessions';
      p.append(a);
      view.append(p);
    }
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
