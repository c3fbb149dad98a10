/* yaml_tree.c — builds a ynode tree from libyaml 0.2.5 events; the only file that includes <yaml.h>.
 *
 * The event API (not yaml_parser_load) is used because it shows what the document API hides:
 * anchors, aliases and explicit tags, which a scenario file must not use, and the nesting depth,
 * which is checked before anything is allocated for the next level.
 */
#include "io/yaml_tree.h"

#include "cdpr/version.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <yaml.h>

ynode *ynode_new(ynode_kind kind, int origin, int line, int col)
{
    ynode *n = calloc(1, sizeof *n);
    if (!n) return NULL;
    n->kind = kind;
    n->origin = origin;
    n->line = line;
    n->col = col;
    return n;
}

ynode *ynode_new_scalar(const char *text, size_t len, int plain, int origin, int line, int col)
{
    ynode *n = ynode_new(YNODE_SCALAR, origin, line, col);
    if (!n) return NULL;
    n->text = malloc(len + 1);
    if (!n->text) {
        free(n);
        return NULL;
    }
    if (len) memcpy(n->text, text, len);
    n->text[len] = '\0';
    n->len = len;
    n->plain = plain;
    return n;
}

int ynode_append(ynode *parent, ynode *key, ynode *val)
{
    if (parent->n == parent->cap) {
        int cap = parent->cap ? 2 * parent->cap : 8;
        ynode **vals = realloc(parent->vals, (size_t)cap * sizeof *vals);
        if (!vals) return -1;
        parent->vals = vals;
        if (parent->kind == YNODE_MAP) {
            ynode **keys = realloc(parent->keys, (size_t)cap * sizeof *keys);
            if (!keys) return -1;
            parent->keys = keys;
        }
        parent->cap = cap;
    }
    if (parent->kind == YNODE_MAP) parent->keys[parent->n] = key;
    parent->vals[parent->n++] = val;
    return 0;
}

void ynode_free(ynode *n)
{
    if (!n) return;
    for (int i = 0; i < n->n; ++i) {
        if (n->keys) ynode_free(n->keys[i]);
        ynode_free(n->vals[i]);
    }
    free(n->keys);
    free(n->vals);
    free(n->text);
    free(n);
}

int ymap_index(const ynode *map, const char *key)
{
    if (!map || map->kind != YNODE_MAP) return -1;
    for (int i = 0; i < map->n; ++i) {
        const ynode *k = map->keys[i];
        if (k && k->text && strcmp(k->text, key) == 0) return i;
    }
    return -1;
}

ynode *ymap_get(const ynode *map, const char *key)
{
    int i = ymap_index(map, key);
    return i < 0 ? NULL : map->vals[i];
}

int ynode_is_null(const ynode *n)
{
    return n && n->kind == YNODE_SCALAR && n->plain &&
           (n->len == 0 || strcmp(n->text, "~") == 0 || strcmp(n->text, "null") == 0 || strcmp(n->text, "Null") == 0 ||
            strcmp(n->text, "NULL") == 0);
}

const char *ynode_kind_phrase(const ynode *n)
{
    if (n->kind == YNODE_MAP) return "a mapping";
    if (n->kind == YNODE_SEQ) return "a list";
    if (ynode_is_null(n)) return "an empty value";
    return n->plain ? "a scalar" : "a quoted string";
}

/* ---- the event loop ---- */

typedef struct frame {
    ynode *node;
    ynode *pending_key; /* mapping: the key whose value comes next (owned here until appended) */
} frame;

typedef struct parse_ctx {
    const ytree_place *place;
    io_diags *d;
    const char *text;
    size_t length;
    frame stack[YTREE_MAX_DEPTH + 1];
    int depth;
    ynode *root;
    int fatal;
} parse_ctx;

static int pos_line(const parse_ctx *c, yaml_mark_t m) { return c->place->fixed_line ? c->place->fixed_line : (int)m.line + 1; }
static int pos_col(const parse_ctx *c, yaml_mark_t m) { return (int)m.column + 1 + c->place->col_offset; }

/* Dotted path of the node about to be added (1-based list indices), for messages. */
static void pending_path(const parse_ctx *c, char *out, size_t size)
{
    size_t len = 0;
    out[0] = '\0';
    for (int i = 0; i < c->depth && len + 1 < size; ++i) {
        const frame *f = &c->stack[i];
        int top = i == c->depth - 1;
        if (f->node->kind == YNODE_SEQ) {
            len += (size_t)snprintf(out + len, size - len, "[%d]", top ? f->node->n + 1 : f->node->n);
        } else {
            const ynode *k = top ? f->pending_key : (f->node->n ? f->node->keys[f->node->n - 1] : NULL);
            if (k && k->text) len += (size_t)snprintf(out + len, size - len, "%s%s", len ? "." : "", k->text);
        }
        if (len >= size) len = size - 1;
    }
}

static void report(parse_ctx *c, yaml_mark_t m, const char *what, const char *name)
{
    char path[IO_PATH_MAX];
    pending_path(c, path, sizeof path);
    io_diag_add(c->d, c->place->origin, pos_line(c, m), pos_col(c, m), path, what, name);
}

/* Checks anchor and tag of a node event; returns 1 if the node must be poisoned. */
static int check_props(parse_ctx *c, yaml_mark_t m, const yaml_char_t *anchor, const yaml_char_t *tag)
{
    if (anchor) report(c, m, "anchors are not allowed ('&%s'): write each value out", (const char *)anchor);
    if (tag) {
        report(c, m, "tags are not allowed ('%s'): values are typed by the schema", (const char *)tag);
        return 1;
    }
    return 0;
}

/* Hands a finished or started node to its parent (or makes it the root). Returns -1 on no memory. */
static int attach(parse_ctx *c, ynode *node, yaml_mark_t m)
{
    if (c->depth == 0) {
        c->root = node;
        return 0;
    }
    frame *top = &c->stack[c->depth - 1];
    if (top->node->kind == YNODE_SEQ) return ynode_append(top->node, NULL, node);
    if (!top->pending_key) {
        if (node->kind != YNODE_SCALAR) {
            report(c, m, "%smapping keys must be plain names, not lists or mappings", "");
            node->poisoned = 1;
        }
        top->pending_key = node;
        return 0;
    }
    int rc = ynode_append(top->node, top->pending_key, node);
    if (rc == 0) top->pending_key = NULL;
    return rc;
}

static void fail_nomem(parse_ctx *c)
{
    c->d->nomem = 1;
    c->fatal = 1;
}

static void on_scalar(parse_ctx *c, const yaml_event_t *e)
{
    int poison = check_props(c, e->start_mark, e->data.scalar.anchor, e->data.scalar.tag);
    ynode *n = ynode_new_scalar((const char *)e->data.scalar.value, e->data.scalar.length,
                                e->data.scalar.style == YAML_PLAIN_SCALAR_STYLE, c->place->origin,
                                pos_line(c, e->start_mark), pos_col(c, e->start_mark));
    if (!n) { fail_nomem(c); return; }
    n->poisoned = poison;
    if (attach(c, n, e->start_mark) != 0) { ynode_free(n); fail_nomem(c); }
}

static void on_alias(parse_ctx *c, const yaml_event_t *e)
{
    report(c, e->start_mark, "aliases are not allowed ('*%s'): write each value out", (const char *)e->data.alias.anchor);
    ynode *n = ynode_new_scalar("", 0, 1, c->place->origin, pos_line(c, e->start_mark), pos_col(c, e->start_mark));
    if (!n) { fail_nomem(c); return; }
    n->poisoned = 1;
    if (attach(c, n, e->start_mark) != 0) { ynode_free(n); fail_nomem(c); }
}

static void on_start(parse_ctx *c, const yaml_event_t *e, ynode_kind kind)
{
    const yaml_char_t *anchor = kind == YNODE_MAP ? e->data.mapping_start.anchor : e->data.sequence_start.anchor;
    const yaml_char_t *tag = kind == YNODE_MAP ? e->data.mapping_start.tag : e->data.sequence_start.tag;
    if (c->depth >= YTREE_MAX_DEPTH) {
        char depth[16];
        snprintf(depth, sizeof depth, "%d", YTREE_MAX_DEPTH);
        report(c, e->start_mark, "nesting deeper than %s levels", depth);
        c->fatal = 1;
        return;
    }
    int poison = check_props(c, e->start_mark, anchor, tag);
    ynode *n = ynode_new(kind, c->place->origin, pos_line(c, e->start_mark), pos_col(c, e->start_mark));
    if (!n) { fail_nomem(c); return; }
    n->poisoned = poison;
    if (attach(c, n, e->start_mark) != 0) { ynode_free(n); fail_nomem(c); return; }
    c->stack[c->depth].node = n;
    c->stack[c->depth].pending_key = NULL;
    c->depth++;
}

static void on_end(parse_ctx *c, yaml_mark_t m)
{
    if (c->depth == 0) return;
    frame *f = &c->stack[--c->depth];
    (void)m;
    if (f->pending_key) { /* cannot happen with a well-formed event stream: a key without value */
        ynode_free(f->pending_key);
        f->pending_key = NULL;
    }
}

/* Line and column (1-based, characters) of a byte offset of the text, for reader errors. */
static void offset_position(const parse_ctx *c, size_t offset, int *line, int *col)
{
    int l = 1, k = 1;
    for (size_t i = 0; i < offset && i < c->length; ++i) {
        unsigned char ch = (unsigned char)c->text[i];
        if (ch == '\n') { l++; k = 1; }
        else if ((ch & 0xC0) != 0x80) k++;
    }
    *line = c->place->fixed_line ? c->place->fixed_line : l;
    *col = k + c->place->col_offset;
}

static void report_parser_error(parse_ctx *c, const yaml_parser_t *p)
{
    const char *problem = p->problem ? p->problem : "unknown problem";
    if (p->error == YAML_MEMORY_ERROR) {
        fail_nomem(c);
        return;
    }
    if (p->error == YAML_READER_ERROR) {
        int line, col;
        offset_position(c, p->problem_offset, &line, &col);
        io_diag_add(c->d, c->place->origin, line, col, "", "invalid text: %s", problem);
    } else if (p->context) {
        io_diag_add(c->d, c->place->origin, pos_line(c, p->problem_mark), pos_col(c, p->problem_mark), "",
                    "YAML syntax error: %s (%s at line %d, column %d)", problem, p->context,
                    pos_line(c, p->context_mark), pos_col(c, p->context_mark));
    } else {
        io_diag_add(c->d, c->place->origin, pos_line(c, p->problem_mark), pos_col(c, p->problem_mark), "",
                    "YAML syntax error: %s", problem);
    }
    c->fatal = 1;
}

int ytree_parse(const char *text, size_t length, const ytree_place *place, io_diags *d, ynode **root)
{
    parse_ctx c;
    memset(&c, 0, sizeof c);
    c.place = place;
    c.d = d;
    c.text = text;
    c.length = length;
    *root = NULL;

    yaml_parser_t parser;
    if (!yaml_parser_initialize(&parser)) {
        d->nomem = 1;
        return -1;
    }
    yaml_parser_set_input_string(&parser, (const unsigned char *)text, length);
    int documents = 0, done = 0;
    while (!done && !c.fatal) {
        yaml_event_t e;
        if (!yaml_parser_parse(&parser, &e)) {
            report_parser_error(&c, &parser);
            break;
        }
        switch (e.type) {
        case YAML_DOCUMENT_START_EVENT:
            if (++documents > 1) {
                io_diag_add(d, place->origin, pos_line(&c, e.start_mark), pos_col(&c, e.start_mark), "",
                            "a second YAML document: a scenario is a single document");
                c.fatal = 1;
            }
            break;
        case YAML_SCALAR_EVENT: on_scalar(&c, &e); break;
        case YAML_ALIAS_EVENT: on_alias(&c, &e); break;
        case YAML_MAPPING_START_EVENT: on_start(&c, &e, YNODE_MAP); break;
        case YAML_SEQUENCE_START_EVENT: on_start(&c, &e, YNODE_SEQ); break;
        case YAML_MAPPING_END_EVENT:
        case YAML_SEQUENCE_END_EVENT: on_end(&c, e.start_mark); break;
        case YAML_STREAM_END_EVENT: done = 1; break;
        default: break;
        }
        yaml_event_delete(&e);
    }
    yaml_parser_delete(&parser);
    if (c.fatal) {
        for (int i = 0; i < c.depth; ++i) ynode_free(c.stack[i].pending_key);
        ynode_free(c.root);
        return -1;
    }
    *root = c.root;
    return 0;
}

int cdpr_yaml_version(char *buf, size_t n)
{
    return snprintf(buf, n, "%s", yaml_get_version_string()); /* <yaml.h> has no version macro */
}
