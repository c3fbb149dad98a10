/* schema_keys.c — every key of a scenario, walked from the schema tables (cdpr_scenario_keys).
 *
 * The walk follows the same tables as the binder and the writer: plain fields report their type
 * and value, nested mappings are walked, lists of mappings are expanded for the entries the
 * scenario holds, and custom fields describe themselves (key_type, alt_tables, n_items/item_at
 * in schema_custom). So a key added to a table is walked without touching this file.
 */
#include <stdio.h>
#include <string.h>

#include "io/schema.h"

typedef struct key_walk {
    const cdpr_scenario *sc;
    void (*fn)(void *user, const cdpr_key_info *key);
    void *user;
    int count;
} key_walk;

static void emit(key_walk *w, const char *path, cdpr_key_type type, int n, const schema_field *f, const void *value,
                 int alternative)
{
    cdpr_key_info k;
    memset(&k, 0, sizeof k);
    k.path = path;
    k.type = type;
    k.n = n;
    k.unit = f->unit ? f->unit : "";
    k.doc = f->doc ? f->doc : "";
    k.value = value;
    k.alternative = alternative;
    k.given = w->sc ? cdpr_scenario_locate(w->sc, path, NULL, NULL) : 0;
    w->count++;
    if (w->fn) w->fn(w->user, &k);
}

static void walk_table(key_walk *w, const char *prefix, const schema_table *t, const void *base, int alternative);
static void walk_alternative(key_walk *w, const char *prefix, const schema_table *const *forms, int a);

static void walk_field(key_walk *w, const char *path, const schema_field *f, const void *base, int alternative)
{
    int alt = alternative || (f->flags & SF_NOWRITE);
    const char *target = base ? (const char *)base + f->offset : NULL;
    const void *value = alt ? NULL : target;
    switch (f->type) {
    case ST_DOUBLE: emit(w, path, CDPR_KEY_NUMBER, 1, f, value, alt); break;
    case ST_INT: emit(w, path, CDPR_KEY_INTEGER, 1, f, NULL, alt); break;
    case ST_SEED: emit(w, path, CDPR_KEY_SEED, 1, f, NULL, alt); break;
    case ST_BOOL: emit(w, path, CDPR_KEY_BOOL, 1, f, NULL, alt); break;
    case ST_ENUM: emit(w, path, CDPR_KEY_CHOICE, 1, f, NULL, alt); break;
    case ST_VEC: emit(w, path, CDPR_KEY_VECTOR, f->n, f, value, alt); break;
    case ST_MAP: walk_table(w, path, f->aux, target, alt); break;
    case ST_CUSTOM: {
        const schema_custom *c = f->aux;
        if (c->key_type) {
            const void *v = (c->key_type == CDPR_KEY_VECTOR || c->key_type == CDPR_KEY_MATRIX ||
                             c->key_type == CDPR_KEY_NUMBER) ? value : NULL;
            emit(w, path, (cdpr_key_type)c->key_type, c->key_n > 0 ? c->key_n : 1, f, v, alt);
        }
        if (c->alt_tables)
            for (int a = 0; c->alt_tables[a]; ++a) walk_alternative(w, path, c->alt_tables, a);
        if (c->list && c->n_items && c->item_at) {
            int n = base ? c->n_items(base) : 0;
            for (int i = 0; i < n; ++i) {
                char p[IO_PATH_MAX];
                io_path_index(p, path, i + 1);
                const void *item = c->item_at(base, i);
                if (c->item_table) walk_table(w, p, c->item_table, item, alt);
                else emit(w, p, CDPR_KEY_VECTOR, c->key_n > 0 ? c->key_n : 3, f, alt ? NULL : item, alt);
            }
        } else if (!c->list && c->item_table) {
            walk_table(w, path, c->item_table, NULL, 1); /* a mapping applied while loading (cable_defaults) */
        }
        break;
    }
    }
}

/* Keys of several alternative tables (a cylinder's and a box's) may repeat ("type"): each path once. */
static int seen_in_earlier(const schema_table *t, int i)
{
    for (int j = 0; j < i; ++j)
        if (strcmp(t->fields[j].key, t->fields[i].key) == 0) return 1;
    return 0;
}

/* Form a of several (a cylinder's keys, then a box's): the keys an earlier form had ("type") are not repeated. */
static void walk_alternative(key_walk *w, const char *prefix, const schema_table *const *forms, int a)
{
    const schema_table *t = forms[a];
    for (int i = 0; i < t->n_fields; ++i) {
        int repeated = seen_in_earlier(t, i);
        for (int b = 0; b < a && !repeated; ++b)
            for (int j = 0; j < forms[b]->n_fields && !repeated; ++j) repeated = strcmp(forms[b]->fields[j].key, t->fields[i].key) == 0;
        if (repeated) continue;
        char p[IO_PATH_MAX];
        io_path_key(p, prefix, t->fields[i].key);
        walk_field(w, p, &t->fields[i], NULL, 1);
    }
}

static void walk_table(key_walk *w, const char *prefix, const schema_table *t, const void *base, int alternative)
{
    for (int i = 0; i < t->n_fields; ++i) {
        if (seen_in_earlier(t, i)) continue;
        char p[IO_PATH_MAX];
        io_path_key(p, prefix, t->fields[i].key);
        walk_field(w, p, &t->fields[i], base, alternative);
    }
}

int cdpr_scenario_keys(const cdpr_scenario *sc, void (*fn)(void *user, const cdpr_key_info *key), void *user)
{
    key_walk w = {sc, fn, user, 0};
    cdpr_scenario defaults;
    const cdpr_scenario *from = sc;
    if (!sc) {
        memset(&defaults, 0, sizeof defaults);
        for (int s = 0; schema_sections[s]; ++s)
            if (schema_sections[s]->defaults) schema_sections[s]->defaults(&defaults);
        from = &defaults;
    }
    for (int s = 0; schema_sections[s]; ++s) {
        const schema_section *sec = schema_sections[s];
        walk_table(&w, sec->name, sec->table, (const char *)from + sec->offset, 0);
    }
    return w.count;
}
