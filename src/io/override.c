/* override.c — `--set KEY=VALUE`: parse the key path, parse the value as YAML, graft it into the tree. */
#include "io/override.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>

static int is_name_start(char c) { return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || c == '_'; }
static int is_name_char(char c) { return is_name_start(c) || (c >= '0' && c <= '9'); }

/* Parses KEY (text[0..len)) into segments; returns 0, or -1 after reporting. */
static int parse_key(const char *text, size_t len, io_override *o, io_diags *d)
{
    size_t pos = 0;
    const int k = o->number;
    for (;;) {
        if (o->n_segs == IO_OVERRIDE_MAX_SEGS) {
            io_diag_add(d, k, k, (int)pos + 1, o->key, "the key has more than %d parts", IO_OVERRIDE_MAX_SEGS);
            return -1;
        }
        if (pos >= len || !is_name_start(text[pos])) {
            io_diag_add(d, k, k, (int)pos + 1, o->key,
                        "expected a key name (letters, digits, '_') in KEY=VALUE, e.g. robot.cables[2].E=1e11");
            return -1;
        }
        io_seg *s = &o->segs[o->n_segs++];
        size_t start = pos;
        while (pos < len && is_name_char(text[pos])) pos++;
        if (pos - start >= sizeof s->name) {
            io_diag_add(d, k, k, (int)start + 1, o->key, "key name too long");
            return -1;
        }
        memcpy(s->name, text + start, pos - start);
        s->name[pos - start] = '\0';
        s->index = 0;
        s->col = (int)start + 1;
        while (pos < len && text[pos] == '[') {
            size_t open = pos++;
            long v = 0;
            size_t digits = 0;
            while (pos < len && text[pos] >= '0' && text[pos] <= '9' && digits < 9) {
                v = 10 * v + (text[pos++] - '0');
                digits++;
            }
            if (digits == 0 || pos >= len || text[pos] != ']') {
                io_diag_add(d, k, k, (int)open + 1, o->key, "expected a list index like [2] (1-based)");
                return -1;
            }
            pos++;
            if (v < 1) {
                io_diag_add(d, k, k, (int)open + 1, o->key, "list indices start at 1 (cables[1] is the first cable)");
                return -1;
            }
            if (o->n_segs == IO_OVERRIDE_MAX_SEGS) {
                io_diag_add(d, k, k, (int)open + 1, o->key, "the key has more than %d parts", IO_OVERRIDE_MAX_SEGS);
                return -1;
            }
            io_seg *ix = &o->segs[o->n_segs++];
            ix->name[0] = '\0';
            ix->index = (int)v;
            ix->col = (int)open + 1;
        }
        if (pos == len) return 0;
        if (text[pos] != '.') {
            io_diag_add(d, k, k, (int)pos + 1, o->key, "unexpected '%c' in the key (use dots and [n])", text[pos]);
            return -1;
        }
        pos++;
    }
}

int io_override_parse(const char *text, int number, io_override *o, io_diags *d)
{
    memset(o, 0, sizeof *o);
    o->number = number;
    const char *eq = strchr(text, '=');
    if (!eq) {
        snprintf(o->key, sizeof o->key, "%s", text);
        io_diag_add(d, number, number, 1, "", "expected KEY=VALUE (e.g. simulation.duration=20), got '%s'", text);
        return -1;
    }
    size_t klen = (size_t)(eq - text);
    snprintf(o->key, sizeof o->key, "%.*s", (int)klen, text);
    if (parse_key(text, klen, o, d) != 0) return -1;
    ytree_place place = {number, number, (int)klen + 1};
    ynode *v = NULL;
    if (ytree_parse(eq + 1, strlen(eq + 1), &place, d, &v) != 0) return -1;
    if (!v || ynode_is_null(v)) {
        ynode_free(v);
        io_diag_add(d, number, number, (int)klen + 2, o->key, "empty value: write KEY=VALUE with a YAML value");
        return -1;
    }
    o->value = v;
    o->ok = 1;
    return 0;
}

static void append_path(char *path, const io_seg *s)
{
    size_t n = strlen(path);
    if (s->index) snprintf(path + n, IO_PATH_MAX - n, "[%d]", s->index);
    else snprintf(path + n, IO_PATH_MAX - n, "%s%s", n ? "." : "", s->name);
}

int io_override_apply(io_override *o, ynode *root, io_diags *d)
{
    const int k = o->number;
    char sofar[IO_PATH_MAX] = "";
    ynode *cur = root;
    if (!o->ok) return -1;
    for (int i = 0; i < o->n_segs; ++i) {
        const io_seg *s = &o->segs[i];
        int last = i == o->n_segs - 1;
        char here[IO_PATH_MAX];
        snprintf(here, sizeof here, "%s", sofar);
        append_path(here, s);
        if (s->index == 0) {
            if (cur->kind != YNODE_MAP) {
                io_diag_add(d, k, k, s->col, o->key, "'%s' is %s, not a mapping: it has no key '%s'", sofar,
                            ynode_kind_phrase(cur), s->name);
                return -1;
            }
            int at = ymap_index(cur, s->name);
            if (at >= 0 && last) {
                ynode_free(cur->vals[at]);
                cur->vals[at] = o->value;
                o->value = NULL;
                return 0;
            }
            if (at >= 0) {
                cur = cur->vals[at];
            } else {
                if (!last && o->segs[i + 1].index) {
                    io_diag_add(d, k, k, o->segs[i + 1].col, o->key, "'%s' is not set, so it has no entry [%d]", here,
                                o->segs[i + 1].index);
                    return -1;
                }
                ynode *key = ynode_new_scalar(s->name, strlen(s->name), 1, k, k, s->col);
                ynode *val = last ? o->value : ynode_new(YNODE_MAP, k, k, s->col);
                if (!key || !val || ynode_append(cur, key, val) != 0) {
                    ynode_free(key);
                    if (!last) ynode_free(val);
                    d->nomem = 1;
                    return -1;
                }
                if (last) {
                    o->value = NULL;
                    return 0;
                }
                cur = val;
            }
        } else {
            if (cur->kind != YNODE_SEQ) {
                io_diag_add(d, k, k, s->col, o->key, "'%s' is %s, not a list: it has no entry [%d]", sofar,
                            ynode_kind_phrase(cur), s->index);
                return -1;
            }
            if (s->index > cur->n) {
                io_diag_add(d, k, k, s->col, o->key, "index %d is beyond the %d entr%s of '%s' (indices start at 1)",
                            s->index, cur->n, cur->n == 1 ? "y" : "ies", sofar);
                return -1;
            }
            if (last) {
                ynode_free(cur->vals[s->index - 1]);
                cur->vals[s->index - 1] = o->value;
                o->value = NULL;
                return 0;
            }
            cur = cur->vals[s->index - 1];
        }
        snprintf(sofar, sizeof sofar, "%s", here);
    }
    return 0;
}

void io_override_free(io_override *o)
{
    ynode_free(o->value);
    o->value = NULL;
}
