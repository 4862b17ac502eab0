// The session view: the world's picture with object ids, the controls, planning (planning.js),
// the rule set, and the per-step charts, all kept live over the session's Server-Sent Events.
import { api, ApiError, download, snapshot, subscribe } from './api.js';
import { lineChart, PALETTE } from './charts.js';
import { h, clear, fmt } from './dom.js';
import { planningPanel } from './planning.js';
import { defaultCard, notationLegend, ruleCard } from './rules.js';
import { numbersPanel } from './numbers.js';
import { coveredExperiencesDialog, ruleHistoryPanel } from './rulehistory.js';

const PICTURE = { width: 640, height: 480 };

export function renderSession(view, id) {
  clear(view);
  let session = null;
  let running = false;
  let history = [];
  let pictureBusy = false, picturePending = false, lastUrl = null;

  const title = h('h1', {}, `Session ${id}`);
  const meta = h('p', { class: 'meta' });
  const message = h('p', { class: 'error', role: 'alert' });

  // The picture, with ids over it; or the state as text for worlds without geometry.
  const img = h('img', { class: 'world', alt: 'The world after the last step', width: PICTURE.width, height: PICTURE.height });
  const labels = h('div', { class: 'labels', 'aria-hidden': 'true' });
  const camera = h('select', { 'aria-label': 'Camera' }, ['front', 'side', 'top'].map((c) => h('option', { value: c }, c)));
  const replayButton = h('button', { type: 'button' }, 'Replay last action');
  const picture = h('figure', { class: 'picture' }, h('div', { class: 'frame' }, img, labels),
    h('figcaption', {}, h('label', {}, 'Camera ', camera), replayButton));
  const stateText = h('pre', { class: 'state', 'aria-label': 'Current state' });

  // Controls.
  const actionSelect = h('select', { 'aria-label': 'Action' });
  const doButton = h('button', { type: 'button' }, 'Do action');
  const countInput = h('input', { type: 'number', min: 1, max: 10000, value: 10, 'aria-label': 'Number of random steps' });
  const runNButton = h('button', { type: 'button' }, 'Run random steps');
  const runButton = h('button', { type: 'button', class: 'primary', 'aria-pressed': 'false' }, 'Run');
  const speed = h('input', { type: 'range', min: 1, max: 20, value: 4, 'aria-label': 'Steps per second' });
  const speedText = h('output', {}, '4 / s');
  const controls = h('section', { class: 'controls', 'aria-label': 'Controls' },
    h('div', { class: 'row' }, actionSelect, doButton),
    h('div', { class: 'row' }, countInput, runNButton),
    h('div', { class: 'row' }, runButton, h('label', {}, 'Speed ', speed), speedText));

  // Rules and charts.
  const rulesBox = h('section', { class: 'rules', 'aria-label': 'Learned rules', 'aria-live': 'polite' });
  // The figures of the last step, explained; the rule set's history; the experiences a rule covers.
  const numbers = numbersPanel();
  const ruleHistory = ruleHistoryPanel(id);
  const covered = coveredExperiencesDialog(id);
  const chartBox = h('section', { class: 'charts', 'aria-label': 'Charts' });
  const charts = {};
  const downloads = h('section', { class: 'downloads' }, h('h2', {}, 'Download'),
    h('button', { type: 'button', onclick: () => saveRules('prada') }, 'Rules (libPRADA)'),
    h('button', { type: 'button', onclick: () => saveRules('json') }, 'Rules (JSON)'),
    h('button', { type: 'button', onclick: saveExperiences }, 'Experiences'),
    h('button', { type: 'button', onclick: saveHistory }, 'History (CSV)'));

  const planning = planningPanel(id, {
    isDesk: () => session?.config.world.kind === 'desk',
    play: (frames, fps) => play(frames, fps),
  });

  view.append(h('div', { class: 'session-view' },
    h('div', { class: 'heading' }, title, meta, message),
    h('div', { class: 'left' }, picture, stateText, controls),
    h('div', { class: 'right' }, planning.element, numbers.element, h('h2', {}, 'Rules'), notationLegend(), rulesBox,
      ruleHistory.element, covered.element),
    chartBox, downloads));

  function setMessage(err) {
    message.textContent = err ? (err.message || String(err)) : '';
  }

  function showMeta() {
    const c = session.config;
    const world = c.world.kind === 'desk' ? `desk world · ${c.world.scenario}` : c.world.kind === 'rules' ? `rules world · ${c.world.name || 'uploaded'}` : 'uploaded data';
    const policy = c.policy?.kind === 'plan' ? `planning ${c.policy.task}` : 'random actions';
    meta.textContent = `${world} · ${policy} · ${c.learner.mode}${c.learner.reduction !== 'none' ? ' + ' + c.learner.reduction + ' reduction' : ''} · α ${c.learner.alpha} · seed ${c.seed} · ${session.steps} steps`;
  }

  async function loadSession() {
    session = await api.get(`/api/v1/sessions/${id}`);
    title.textContent = session.name || `Session ${id}`;
    showMeta();
    picture.hidden = session.config.world.kind !== 'desk';
    actionSelect.disabled = doButton.disabled = !session.has_world;
    numbers.setHasWorld(session.has_world);
    runNButton.textContent = session.config.policy?.kind === 'plan' ? 'Run steps' : 'Run random steps';
    countInput.setAttribute('aria-label', session.config.policy?.kind === 'plan' ? 'Number of steps' : 'Number of random steps');
  }

  async function loadActions() {
    if (!session?.has_world) return;
    const { actions } = await api.get(`/api/v1/sessions/${id}/actions`);
    const keep = actionSelect.value;
    clear(actionSelect).append(...actions.map((a) => h('option', { value: a, selected: a === keep }, a)));
  }

  async function loadRules() {
    const r = await api.get(`/api/v1/sessions/${id}/rules`);
    const changed = new Set(r.changed);
    clear(rulesBox);
    if (!r.rules.length) rulesBox.append(h('p', { class: 'empty' }, 'No rules yet: only the default rule.'));
    r.rules.forEach((rule, i) => rulesBox.append(ruleCard(rule, i, changed.has(i),
      { covered: r.covered?.[i], onShowCovered: (index) => covered.show(index) })));
    if (r.changed.length) ruleHistory.refresh().catch(setMessage);
    rulesBox.append(defaultCard(r.default_rule));
  }

  async function loadState() {
    const s = await api.get(`/api/v1/sessions/${id}/state`);
    stateText.textContent = s.text;
  }

  function placeLabels(list) {
    clear(labels);
    for (const l of list) {
      if (!l.visible) continue;
      labels.append(h('span', { class: 'label', style: `left:${(100 * l.x) / PICTURE.width}%;top:${(100 * l.y) / PICTURE.height}%` }, String(l.id)));
    }
  }

  async function loadPicture() {
    if (picture.hidden || playing) return;
    if (pictureBusy) { picturePending = true; return; }
    pictureBusy = true;
    try {
      const snap = await snapshot(id, { ...PICTURE, camera: camera.value });
      if (lastUrl) URL.revokeObjectURL(lastUrl);
      lastUrl = snap.url;
      img.src = snap.url;
      placeLabels(snap.labels);
    } catch (err) {
      setMessage(err);
    } finally {
      pictureBusy = false;
      if (picturePending) { picturePending = false; loadPicture(); }
    }
  }

  // Shows frames in the picture one after another, then the world as it is now.
  let playing = false;
  async function play(frames, fps) {
    playing = true;
    try {
      for (const frame of frames) {
        img.src = `data:image/png;base64,${frame.png}`;
        placeLabels(frame.labels);
        await new Promise((ok) => setTimeout(ok, 1000 / (fps || 10)));
      }
    } finally {
      playing = false;
    }
    await loadPicture();
  }

  async function replay() {
    replayButton.disabled = true;
    try {
      const r = await api.get(`/api/v1/sessions/${id}/replay?width=${PICTURE.width}&height=${PICTURE.height}&camera=${camera.value}`);
      await play(r.frames, r.fps);
    } catch (err) {
      setMessage(err);
    } finally {
      replayButton.disabled = false;
    }
  }

  function makeCharts() {
    clear(chartBox);
    const box = (title) => {
      const el = h('div', { class: 'chart', role: 'img', 'aria-label': title });
      chartBox.append(el);
      return el;
    };
    charts.score = lineChart(box('Score per step'), { title: 'Score', yLabel: 'score', series: [{ label: 'score', color: PALETTE[3] }] });
    charts.time = lineChart(box('Learning time per step'), { title: 'Learning time', yLabel: 'ms', series: [{ label: 'learning ms', color: PALETTE[4] }] });
    charts.experiences = lineChart(box('Experiences seen and stored'), {
      title: 'Experiences', yLabel: 'count',
      series: [{ label: 'seen', color: PALETTE[1] }, { label: 'stored', color: PALETTE[2] }] });
    charts.rules = lineChart(box('Number of rules'), { title: 'Rules', yLabel: 'rules', series: [{ label: 'rules', color: PALETTE[0] }] });
  }

  function drawCharts() {
    const steps = history.map((r) => r.step);
    charts.score.setData([steps, history.map((r) => r.score)]);
    charts.time.setData([steps, history.map((r) => r.learn_ms)]);
    charts.experiences.setData([steps, history.map((r) => r.experiences_seen), history.map((r) => r.experiences_stored)]);
    charts.rules.setData([steps, history.map((r) => r.rules)]);
  }

  async function loadHistory() {
    history = (await api.get(`/api/v1/sessions/${id}/history`)).history;
    drawCharts();
    numbers.update(history[history.length - 1], history);
    await planning.load(session, history);
  }

  // After a job: only the steps after the last one the charts have (a long history is large).
  async function loadNewHistory() {
    const last = history.length ? history[history.length - 1].step : 0;
    const news = (await api.get(`/api/v1/sessions/${id}/history?since=${last}`)).history;
    if (!news.length) return;
    // Step events may have arrived meanwhile: merge by step number.
    const byStep = new Map(history.map((r) => [r.step, r]));
    for (const r of news) byStep.set(r.step, r);
    history = [...byStep.values()].sort((a, b) => a.step - b.step);
    drawCharts();
    numbers.update(history[history.length - 1], history);
    await planning.load(session, history);
  }

  async function reloadAll() {
    try {
      await loadSession();
      await Promise.all([loadRules(), loadState(), loadHistory(), loadActions(), loadPicture()]);
      setMessage(null);
    } catch (err) {
      setMessage(err);
    }
  }

  // Each step event: extend the charts and refresh what the step changed. Refreshes are
  // coalesced, so a fast run does not queue up requests.
  let refreshQueued = false;
  function onStep(record) {
    if (!history.length || record.step > history[history.length - 1].step) {
      history.push(record);
      drawCharts();
      numbers.update(record);
    }
    planning.step(record).catch(setMessage);
    if (session && record.step > session.steps) {
      session.steps = record.step;
      showMeta();
    }
    if (refreshQueued) return;
    refreshQueued = true;
    requestAnimationFrame(async () => {
      refreshQueued = false;
      try {
        await Promise.all([loadRules(), loadState(), loadActions(), loadPicture()]);
      } catch (err) {
        setMessage(err);
      }
    });
  }

  async function step(body) {
    try {
      setMessage(null);
      return await api.post(`/api/v1/sessions/${id}/steps`, body);
    } catch (err) {
      setMessage(err);
      throw err;
    }
  }

  doButton.addEventListener('click', () => step({ action: actionSelect.value }).catch(() => {}));
  runNButton.addEventListener('click', () => step({ count: Number(countInput.value) }).catch(() => {}));
  speed.addEventListener('input', () => { speedText.textContent = `${speed.value} / s`; });
  camera.addEventListener('change', loadPicture);
  replayButton.addEventListener('click', replay);

  async function runLoop() {
    while (running && view.isConnected) {
      const t0 = performance.now();
      try {
        await step({});
      } catch (err) {
        if (!(err instanceof ApiError) || err.code !== 'busy') {
          setRunning(false);
          break;
        }
      }
      const wait = 1000 / Number(speed.value) - (performance.now() - t0);
      if (wait > 0) await new Promise((ok) => setTimeout(ok, wait));
    }
  }
  function setRunning(on) {
    running = on;
    runButton.textContent = on ? 'Pause' : 'Run';
    runButton.setAttribute('aria-pressed', String(on));
    if (on) runLoop();
  }
  runButton.addEventListener('click', () => setRunning(!running));

  async function saveRules(format) {
    if (format === 'prada') download(`${id}-rules.dat`, await api.text(`/api/v1/sessions/${id}/rules?format=prada`));
    else download(`${id}-rules.json`, JSON.stringify(await api.get(`/api/v1/sessions/${id}/rules`), null, 1), 'application/json');
  }
  async function saveExperiences() {
    let text = '';
    for (let offset = 0; ; offset += 10000) {
      const page = await api.text(`/api/v1/sessions/${id}/experiences?format=prada&offset=${offset}&limit=10000`);
      if (!page.trim()) break;
      text += page;
    }
    download(`${id}-experiences.dat`, text);
  }
  async function saveHistory() {
    download(`${id}-history.csv`, await api.text(`/api/v1/sessions/${id}/history?format=csv`), 'text/csv');
  }

  makeCharts();
  // Every (re)connection reloads everything: the server may have restarted in between.
  const unsubscribe = subscribe(`/api/v1/sessions/${id}/events`, {
    step: onStep,
    job: () => loadNewHistory().catch(setMessage),
    deleted: () => { location.hash = '#/'; },
  }, reloadAll);
  return () => {
    running = false;
    unsubscribe();
  };
}
