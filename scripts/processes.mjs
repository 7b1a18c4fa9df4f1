/**
 * The processes under this one (Chromium and its helpers, for the measurement scripts), read
 * from Linux's /proc.
 */
import { readdirSync, readFileSync } from 'node:fs';

/**
 * Every process under this one: its pid and the CPU time it has used (clock ticks, user +
 * system).
 * @returns {{pid: number, ticks: number}[]}
 */
export function descendants() {
  const stats = [];
  for (const entry of readdirSync('/proc')) {
    if (!/^\d+$/.test(entry)) continue;
    try {
      const stat = readFileSync(`/proc/${entry}/stat`, 'utf8');
      const fields = stat.slice(stat.lastIndexOf(')') + 2).split(' ');
      stats.push({ pid: Number(entry), ppid: Number(fields[1]), ticks: Number(fields[11]) + Number(fields[12]) });
    } catch {
      // It ended meanwhile.
    }
  }
  const under = new Set([process.pid]);
  const found = [];
  for (let grew = true; grew; ) {
    grew = false;
    for (const s of stats) {
      if (!under.has(s.pid) && under.has(s.ppid)) {
        under.add(s.pid);
        found.push({ pid: s.pid, ticks: s.ticks });
        grew = true;
      }
    }
  }
  return found;
}
