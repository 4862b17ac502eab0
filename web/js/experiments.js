// Experiments: the six-setting comparison of the thesis, launched in the background; its
// progress while it runs, then runtime and score per step (mean ± one standard deviation),
// the final figures and the CSV.
import { api, ApiError, download, subscribe } from './api.js';
import { bandChart } from './charts.js';
import { h, clear, fmt } from './dom.js';

const SETTINGS = ['batch', 'incremental', 'batch+exact', 'batch+abstract', 'incremental+exact', 'incremental+abstract'];

function launchForm() {
  const world = h('select', { id: 'x-world', 'data-field': 'world' },
    h('option', { value: 'desk:thesis' }, 'Desk world · thesis'),
    h('option', { value: 'desk:tower' }, 'Desk world · tower'),
    h('option', { value: 'desk:balls' }, 'Desk world · balls'),
    h('option', { value: 'rules:slippery', selected: true }, 'Rules world · slippery gripper'));
  const runs = h('input', { id: 'x-runs', type: 'number', min: 1, max: 200, value: 10, 'data-field': 'runs' });
  const steps = h('input', { id: 'x-steps', type: 'number', min: 1, max: 1000, value: 50, 'data-field': 'steps' });
  const seed = h('input', { id: 'x-seed', type: 'number', min: 0, value: 1, 'data-field': 'seed' });
  const boxes = SETTINGS.map((s) => h('label', { class: 'check' }, h('input', { type: 'checkbox', value: s, checked: true }), s));
  const error = h('p', { class: 'error', role: 'alert' });
  const submit = h('button', { type: 'submit', class: 'primary' }, 'Run experiment');
  const form = h('form', { class: 'create', novalidate: true, 'aria-label': 'Run an experiment' },
    h('h2', {}, 'New experiment'),
    h('div', { class: 'field' }, h('label', { for: 'x-world' }, 'World'), world),
    h('div', { class: 'field' }, h('label', { for: 'x-runs' }, 'Runs'), runs),
    h('div', { class: 'field' }, h('label', { for: 'x-steps' }, 'Steps per run'), steps),
    h('div', { class: 'field' }, h('label', { for: 'x-seed' }, 'Seed'), seed),
    h('fieldset', { 'data-field': 'settings' }, h('legend', {}, 'Settings'), boxes),
    error, submit);
  form.addEventListener('submit', async (e) => {
    e.preventDefault();
    error.textContent = '';
    const [kind, name] = world.value.split(':');
    const body = {
      world: kind === 'desk' ? { kind, scenario: name } : { kind, name },
      runs: Number(runs.value), steps: Number(steps.value), seed: Number(seed.value),
      settings: boxes.map((b) => b.firstChild).filter((c) => c.checked).map((c) => c.value),
    };
    submit.disabled = true;
    try {
      const { experiment } = await api.post('/api/v1/experiments', body);
      location.hash = `#/experiments/${experiment.id}`;
    } catch (err) {
      error.textContent = err instanceof ApiError && err.field ? `${err.field}: ${err.message}` : err.message;
      form.querySelector(`[data-field="${err.field}"]`)?.focus();
    } finally {
      submit.disabled = false;
    }
  });
  return form;
}

export async function renderExperiments(view) {
  clear(view);
  const list = h('ul', { class: 'session-list', 'aria-label': 'Experiments' });
  view.append(h('div', { class: 'two-column' }, h('section', {}, h('h1', {}, 'Experiments'), list), launchForm()));
  const { experiments } = await api.get('/api/v1/experiments');
  if (!experiments.length) list.append(h('li', { class: 'empty' }, 'No experiments yet.'));
  for (const e of experiments.reverse()) {
    const w = e.request.world || {};
    list.append(h('li', {},
      h('a', { href: `#/experiments/${e.id}` }, h('strong', {}, e.id)),
      h('span', { class: 'meta' }, `${w.kind}: ${w.scenario || w.name || ''} · ${e.request.runs} runs × ${e.request.steps} steps`),
      h('span', { class: `meta status-${e.status}` }, `${e.status} (${e.runs_done}/${e.runs})`)));
  }
}

function finalTable(summary) {
  const rows = summary.settings.map((s) => {
    const points = summary.summary[s];
    const last = points[points.length - 1];
    const mean = points.reduce((a, p) => a + p.mean_seconds, 0) / points.length;
    return h('tr', {}, h('th', { scope: 'row' }, s), h('td', {}, fmt(1e3 * mean, 3)), h('td', {}, fmt(1e3 * last.mean_seconds, 3)),
      h('td', {}, `${fmt(last.mean_score)} ± ${fmt(last.sd_score)}`), h('td', {}, fmt(last.mean_experiences_stored, 1)),
      h('td', {}, fmt(last.mean_rules, 1)));
  });
  return h('table', { class: 'figures' },
    h('caption', {}, `After step ${summary.steps}, mean over ${summary.runs} runs`),
    h('thead', {}, h('tr', {}, ['setting', 'ms/step (mean)', 'ms at last step', 'score at last step', 'stored', 'rules'].map((t) => h('th', { scope: 'col' }, t)))),
    h('tbody', {}, rows));
}

export function renderExperiment(view, id) {
  clear(view);
  const title = h('h1', {}, `Experiment ${id}`);
  const meta = h('p', { class: 'meta' });
  const bar = h('progress', { max: 1, value: 0, 'aria-label': 'Runs done' });
  const barText = h('span', { class: 'meta' });
  const cancel = h('button', { type: 'button' }, 'Cancel');
  const results = h('section', { class: 'results', 'aria-live': 'polite' });
  const message = h('p', { class: 'error', role: 'alert' });
  view.append(h('div', { class: 'experiment-view' }, title, meta, h('div', { class: 'row progress' }, bar, barText, cancel), message, results));

  let shown = false;
  function show(e) {
    const r = e.request;
    const w = r.world || {};
    meta.textContent = `${w.kind}: ${w.scenario || w.name || ''} · ${r.runs} runs × ${r.steps} steps · seed ${r.seed} · ${e.status}`;
    bar.max = e.runs || 1;
    bar.value = e.runs_done;
    barText.textContent = `${e.runs_done} / ${e.runs} runs`;
    cancel.hidden = e.status !== 'running';
    if (e.error) message.textContent = e.error;
    if (e.summary && !shown) {
      shown = true;
      drawResults(e.summary);
    }
  }

  function drawResults(summary) {
    clear(results);
    const runtime = h('div', { class: 'chart', role: 'img', 'aria-label': 'Learning time per step, mean and one standard deviation' });
    const score = h('div', { class: 'chart', role: 'img', 'aria-label': 'Score per step, mean and one standard deviation' });
    const csv = h('button', { type: 'button' }, 'Download steps.csv');
    csv.addEventListener('click', async () => download(`${id}-steps.csv`, await api.text(`/api/v1/experiments/${id}?format=csv`), 'text/csv'));
    results.append(h('div', { class: 'charts two' }, runtime, score), finalTable(summary), csv);
    const per = (key, scale) => summary.settings.map((s) => {
      const points = summary.summary[s];
      return { steps: points.map((p) => p.step), mean: points.map((p) => scale * p[`mean_${key}`]), sd: points.map((p) => scale * p[`sd_${key}`]) };
    });
    bandChart(runtime, { title: 'Learning time per step', settings: summary.settings, yLabel: 'ms', nonNegative: true }).setData(per('seconds', 1e3));
    bandChart(score, { title: 'Score', settings: summary.settings, yLabel: 'score' }).setData(per('score', 1));
  }

  async function load() {
    try {
      const { experiment } = await api.get(`/api/v1/experiments/${id}`);
      show(experiment);
    } catch (err) {
      message.textContent = err.message;
    }
  }
  cancel.addEventListener('click', async () => {
    try {
      await api.del(`/api/v1/experiments/${id}`);
    } catch (err) {
      message.textContent = err.message;
    }
  });
  const unsubscribe = subscribe(`/api/v1/experiments/${id}/events`, {
    progress: (p) => { bar.value = p.runs_done; barText.textContent = `${p.runs_done} / ${p.runs} runs`; },
    done: () => load(),
  }, load);
  return unsubscribe;
}
