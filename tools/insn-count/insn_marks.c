/* insn_marks: a QEMU TCG plugin (user mode) that counts the guest instructions executed
 * between marks: calls to functions named gimbal_insn_mark_begin__<section> and
 * gimbal_insn_mark_end in the guest program (platform/mcu/selftest/src/main_insn.cpp).
 *
 * Every translated block adds its instruction count to one counter (an inline add, cheap). A
 * block that starts a mark function (its first instruction's symbol is a mark's name: the
 * marks are one-block functions, entered only by calls) gets a callback instead, which adds
 * its count and then, for a begin mark, opens <section> at the counter's value and, for the end
 * mark, closes the open section: count = counter(end) - counter(begin). So a section's count is
 * every instruction after the begin mark's block up to and including the end mark's block; the
 * marks' own share is what the "empty" sections count, and tools/insn-count subtracts it.
 *
 * Output (out=FILE, or QEMU's log, stderr by default), one line per section in order of first
 * use, raw counts:  section <name> calls <n> mean <x> min <a> max <b>
 * then:  total <instructions of the whole run>  and  errors <n>  (an end without a begin, a
 * begin inside an open section, or more than 32 sections).
 * Usage: qemu-aarch64 -L / -plugin build/insn-count/insn_marks.so,out=FILE PROGRAM ARGS
 * Single-threaded guests only (one counter, no atomics): main_insn.cpp is one. */
#include <inttypes.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "qemu_plugin_api.h"

QEMU_PLUGIN_EXPORT int qemu_plugin_version = QEMU_PLUGIN_VERSION;

enum { kMaxSections = 32 };
static const char kBeginPrefix[] = "gimbal_insn_mark_begin__";
static const char kEndName[] = "gimbal_insn_mark_end";

struct Section {
  char name[64];
  uint64_t calls;
  uint64_t sum;
  uint64_t min;
  uint64_t max;
};

/* A mark block: its instruction count and what it does (section index, or -1 for the end). */
struct MarkBlock {
  uint64_t n_insns;
  int section;
};

static uint64_t g_insns;
static struct Section g_sections[kMaxSections];
static int g_n_sections;
static int g_open = -1;
static uint64_t g_open_at;
static uint64_t g_errors;
static char g_out_path[512];

static int section_index(const char* name) {
  for (int i = 0; i < g_n_sections; ++i) {
    if (strcmp(g_sections[i].name, name) == 0) {
      return i;
    }
  }
  if (g_n_sections == kMaxSections || strlen(name) >= sizeof g_sections[0].name) {
    return -2;
  }
  struct Section* s = &g_sections[g_n_sections];
  memset(s, 0, sizeof *s);
  strcpy(s->name, name);
  s->min = UINT64_MAX;
  return g_n_sections++;
}

static void on_mark(unsigned int vcpu_index, void* userdata) {
  (void)vcpu_index;
  const struct MarkBlock* m = userdata;
  g_insns += m->n_insns;
  if (m->section == -1) {
    if (g_open < 0) {
      ++g_errors;
      return;
    }
    struct Section* s = &g_sections[g_open];
    const uint64_t n = g_insns - g_open_at;
    ++s->calls;
    s->sum += n;
    s->min = n < s->min ? n : s->min;
    s->max = n > s->max ? n : s->max;
    g_open = -1;
    return;
  }
  if (g_open >= 0 || m->section < 0) {
    ++g_errors;
  }
  g_open = m->section;
  g_open_at = g_insns;
}

static void on_translate(qemu_plugin_id_t id, struct qemu_plugin_tb* tb) {
  (void)id;
  const size_t n = qemu_plugin_tb_n_insns(tb);
  const char* sym = n > 0 ? qemu_plugin_insn_symbol(qemu_plugin_tb_get_insn(tb, 0)) : NULL;
  int section = -3; /* not a mark */
  if (sym != NULL && strcmp(sym, kEndName) == 0) {
    section = -1;
  } else if (sym != NULL && strncmp(sym, kBeginPrefix, sizeof kBeginPrefix - 1) == 0) {
    section = section_index(sym + sizeof kBeginPrefix - 1);
  }
  if (section == -3) {
    qemu_plugin_register_vcpu_tb_exec_inline(tb, QEMU_PLUGIN_INLINE_ADD_U64, &g_insns, n);
    return;
  }
  /* One per translation of a mark's block (a handful per run), kept for the run's lifetime. */
  struct MarkBlock* m = malloc(sizeof *m);
  if (m == NULL) {
    ++g_errors;
    qemu_plugin_register_vcpu_tb_exec_inline(tb, QEMU_PLUGIN_INLINE_ADD_U64, &g_insns, n);
    return;
  }
  m->n_insns = n;
  m->section = section;
  qemu_plugin_register_vcpu_tb_exec_cb(tb, on_mark, QEMU_PLUGIN_CB_NO_REGS, m);
}

static void on_exit(qemu_plugin_id_t id, void* userdata) {
  (void)id;
  (void)userdata;
  char line[512]; /* a name is under 64 bytes, each number under 24 */
  FILE* out = g_out_path[0] != '\0' ? fopen(g_out_path, "w") : NULL;
  for (int i = 0; i < g_n_sections; ++i) {
    const struct Section* s = &g_sections[i];
    const double mean = s->calls > 0 ? (double)s->sum / (double)s->calls : 0.0;
    snprintf(line, sizeof line, "section %.63s calls %" PRIu64 " mean %.3f min %" PRIu64
             " max %" PRIu64 "\n", s->name, s->calls, mean, s->calls > 0 ? s->min : 0, s->max);
    out != NULL ? (void)fputs(line, out) : qemu_plugin_outs(line);
  }
  snprintf(line, sizeof line, "total %" PRIu64 "\nerrors %" PRIu64 "\n", g_insns,
           g_errors + (g_open >= 0 ? 1U : 0U));
  out != NULL ? (void)fputs(line, out) : qemu_plugin_outs(line);
  if (out != NULL) {
    fclose(out);
  }
}

QEMU_PLUGIN_EXPORT int qemu_plugin_install(qemu_plugin_id_t id, const qemu_info_t* info, int argc,
                                           char** argv) {
  (void)info;
  for (int i = 0; i < argc; ++i) {
    if (strncmp(argv[i], "out=", 4) == 0 && strlen(argv[i] + 4) < sizeof g_out_path) {
      strcpy(g_out_path, argv[i] + 4);
    } else {
      fprintf(stderr, "insn_marks: unknown argument '%s' (only out=FILE)\n", argv[i]);
      return 1;
    }
  }
  qemu_plugin_register_vcpu_tb_trans_cb(id, on_translate);
  qemu_plugin_register_atexit_cb(id, on_exit, NULL);
  return 0;
}
