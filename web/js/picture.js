// The ids over the world's picture, and what selecting one of them shows: the state's atoms
// about that object, and the rules whose action could take it as its argument now.
import { h } from './dom.js';

const CLOSE = 18;  // px: labels nearer than this to an earlier one are moved up to stay readable

// Buttons for the label anchors `list` ([{id, x, y, visible, kind?}] in pixels of `size`).
// Every object gets its id, hidden ones too (drawn dashed: under another object, or held);
// the gripper (id < 0) is marked but not selectable.
export function selectableLabels(list, size, selected, onSelect) {
  const placed = [];
  const out = [];
  for (const l of list) {
    if (!(l.x > 0 && l.y > 0 && l.x < size.width && l.y < size.height)) continue;  // out of view
    let y = l.y;
    while (placed.some((p) => Math.abs(p.x - l.x) < 2.2 * CLOSE && Math.abs(p.y - y) < CLOSE)) y -= CLOSE;
    placed.push({ x: l.x, y });
    const style = `left:${(100 * l.x) / size.width}%;top:${(100 * y) / size.height}%`;
    if (l.id < 0 || l.kind === 'gripper') {
      out.push(h('span', { class: 'label gripper', style, title: 'the gripper' }, 'gripper'));
      continue;
    }
    const hidden = !l.visible;
    const b = h('button', {
      type: 'button', class: `label${hidden ? ' occluded' : ''}${l.id === selected ? ' selected' : ''}`, style,
      'data-object': l.id, 'aria-pressed': String(l.id === selected),
      title: `${l.kind ? l.kind + ' ' : ''}${l.id}${hidden ? ' (hidden from this camera)' : ''}: click to show what concerns it`,
    }, String(l.id));
    b.addEventListener('click', () => onSelect(l.id));
    out.push(b);
  }
  return out;
}

function holds(atoms, symbol, args) {
  return atoms.some((a) => a.symbol === symbol && a.args.length === args.length && a.args.every((x, i) => x === args[i]));
}

// For object `id` and a state body (GET .../state): `atoms`, the texts of the state's atoms
// (derived ones included) that mention it; `rule(r)`, true when rule r's action could take the
// object as its first argument now: every context literal over the action's variables alone
// (or none) holds with the object in their place. Literals with deictic variables are not
// checked (they need a search over the other objects).
export function objectFilter(id, body) {
  const all = [...(body.state?.atoms ?? []), ...(body.derived ?? [])];
  const atoms = all.filter((a) => a.args.includes(id)).map((a) => `${a.symbol}(${a.args.join(' ')})`);
  const rule = (r) => {
    const args = r.action.args;
    if (!args.length) return false;
    const bind = { [args[0]]: id };
    for (const l of r.context) {
      if (l.relation !== 'true' && l.relation !== 'false') continue;
      if (!l.args.every((a) => a in bind)) continue;
      const truth = holds(all, l.symbol, l.args.map((a) => bind[a]));
      if (truth !== (l.relation === 'true')) return false;
    }
    return true;
  };
  return { atoms, rule };
}
