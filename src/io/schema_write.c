/* schema_write.c — writes bound structs back as YAML through the schema tables, and the schema
 * reference (the tables of docs/scenario.md) from the same tables.
 *
 * Doubles are printed with "%.17g": 17 significant digits identify every double uniquely, so
 * reading the text back with strtod gives the same bits (C17 7.21.6.1 with DECIMAL_DIG = 17).
 */
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "io/schema.h"

void io_w_key(io_writer *w, const char *key)
{
    if (w->dash) {
        fprintf(w->f, "%*s- %s:", w->indent - 2, "", key);
        w->dash = 0;
    } else {
        fprintf(w->f, "%*s%s:", w->indent, "", key);
    }
}

void io_w_double(FILE *f, double v) { fprintf(f, "%.17g", v); }

void io_w_vec(FILE *f, const double *v, int count)
{
    fputc('[', f);
    for (int k = 0; k < count; ++k) {
        if (k) fputs(", ", f);
        io_w_double(f, v[k]);
    }
    fputc(']', f);
}

void io_write_field(io_writer *w, const schema_field *f, const void *base)
{
    if (f->flags & SF_NOWRITE) return;
    if (f->write_if && !f->write_if(base)) return;
    const char *target = (const char *)base + f->offset;
    int iv;
    double dv;
    switch (f->type) {
    case ST_DOUBLE:
        memcpy(&dv, target, sizeof dv);
        io_w_key(w, f->key);
        fputc(' ', w->f);
        io_w_double(w->f, dv);
        fputc('\n', w->f);
        break;
    case ST_SEED: {
        uint64_t u;
        memcpy(&u, target, sizeof u);
        io_w_key(w, f->key);
        fprintf(w->f, " %llu\n", (unsigned long long)u);
        break;
    }
    case ST_INT:
    case ST_BOOL:
    case ST_ENUM:
        memcpy(&iv, target, sizeof iv);
        io_w_key(w, f->key);
        if (f->type == ST_INT) fprintf(w->f, " %d\n", iv);
        else if (f->type == ST_BOOL) fprintf(w->f, " %s\n", iv ? "true" : "false");
        else fprintf(w->f, " %s\n", io_enum_name((const schema_enum *)f->aux, iv));
        break;
    case ST_VEC: {
        double v[16];
        memcpy(v, target, (size_t)f->n * sizeof v[0]);
        io_w_key(w, f->key);
        fputc(' ', w->f);
        io_w_vec(w->f, v, f->n);
        fputc('\n', w->f);
        break;
    }
    case ST_MAP: {
        const schema_table *t = f->aux;
        if (t->write_if && !t->write_if(target)) break;
        io_w_key(w, f->key);
        fputc('\n', w->f);
        w->indent += 2;
        io_write_table(w, t, target);
        w->indent -= 2;
        break;
    }
    case ST_CUSTOM: {
        const schema_custom *c = f->aux;
        if (c->write) c->write(w, f, base);
        break;
    }
    }
}

void io_write_table(io_writer *w, const schema_table *t, const void *base)
{
    for (int i = 0; i < t->n_fields; ++i) io_write_field(w, &t->fields[i], base);
}

cdpr_status cdpr_scenario_write_yaml(const cdpr_scenario *sc, FILE *out)
{
    if (!sc || !out) return CDPR_ERR_INPUT;
    fprintf(out, "# cdpr %s resolved scenario: every parameter in effect, defaults included.\n", CDPR_VERSION_STRING);
    fprintf(out, "# source: %s\n", sc->source ? sc->source : "(built in memory)");
    io_writer w = {out, 2, 0, sc};
    for (int s = 0; schema_sections[s]; ++s) {
        const schema_section *sec = schema_sections[s];
        fprintf(out, "%s:\n", sec->name);
        w.indent = 2;
        io_write_table(&w, sec->table, (const char *)sc + sec->offset);
    }
    return ferror(out) ? CDPR_ERR_IO : CDPR_OK;
}

/* ---- the schema reference ---- */

static void type_text(const schema_field *f, char *out, size_t size)
{
    if (f->type_doc) {
        snprintf(out, size, "%s", f->type_doc);
        return;
    }
    switch (f->type) {
    case ST_DOUBLE: snprintf(out, size, "number"); break;
    case ST_INT: snprintf(out, size, "integer"); break;
    case ST_SEED: snprintf(out, size, "unsigned integer"); break;
    case ST_BOOL: snprintf(out, size, "true/false"); break;
    case ST_VEC:
        if (f->n == 3) snprintf(out, size, "[x, y, z]");
        else snprintf(out, size, "list of %d numbers", f->n);
        break;
    case ST_ENUM: {
        const schema_enum *e = f->aux;
        size_t len = 0;
        out[0] = '\0';
        for (int i = 0; i < e->n && len < size; ++i)
            len += (size_t)snprintf(out + len, size - len, "%s`%s`", i ? " \\| " : "", e->values[i].name);
        break;
    }
    case ST_MAP: snprintf(out, size, "mapping"); break;
    case ST_CUSTOM: snprintf(out, size, "%s", ((const schema_custom *)f->aux)->type_doc); break;
    }
}

static void default_text(const schema_field *f, const void *base, char *out, size_t size)
{
    const char *target = (const char *)base + f->offset;
    int iv;
    double dv;
    if (f->flags & SF_REQUIRED) {
        snprintf(out, size, "required");
        return;
    }
    if (f->default_doc) {
        snprintf(out, size, "%s", f->default_doc);
        return;
    }
    if (!base) {
        snprintf(out, size, " ");
        return;
    }
    switch (f->type) {
    case ST_DOUBLE: memcpy(&dv, target, sizeof dv); snprintf(out, size, "%.10g", dv); break;
    case ST_INT: memcpy(&iv, target, sizeof iv); snprintf(out, size, "%d", iv); break;
    case ST_SEED: {
        uint64_t u;
        memcpy(&u, target, sizeof u);
        snprintf(out, size, "%llu", (unsigned long long)u);
        break;
    }
    case ST_BOOL: memcpy(&iv, target, sizeof iv); snprintf(out, size, "%s", iv ? "true" : "false"); break;
    case ST_ENUM: memcpy(&iv, target, sizeof iv); snprintf(out, size, "`%s`", io_enum_name(f->aux, iv)); break;
    case ST_VEC: {
        size_t len = (size_t)snprintf(out, size, "[");
        for (int k = 0; k < f->n && len < size; ++k) {
            memcpy(&dv, target + (size_t)k * sizeof dv, sizeof dv);
            len += (size_t)snprintf(out + len, size - len, "%s%.10g", k ? ", " : "", dv);
        }
        if (len < size) snprintf(out + len, size - len, "]");
        break;
    }
    case ST_MAP: snprintf(out, size, " "); break;
    case ST_CUSTOM: {
        const schema_custom *c = f->aux;
        snprintf(out, size, "%s", c->default_doc ? c->default_doc : " ");
        break;
    }
    }
}

static void reference_rows(FILE *out, const char *prefix, const schema_table *t, const void *base)
{
    for (int i = 0; i < t->n_fields; ++i) {
        const schema_field *f = &t->fields[i];
        char key[IO_PATH_MAX], type[256], def[256];
        io_path_key(key, prefix, f->key);
        type_text(f, type, sizeof type);
        default_text(f, base, def, sizeof def);
        fprintf(out, "| `%s` | %s | %s | %s | %s |\n", key, type, f->unit && f->unit[0] ? f->unit : " ", def, f->doc);
        if (f->type == ST_MAP) reference_rows(out, key, f->aux, base ? (const char *)base + f->offset : NULL);
        if (f->type == ST_CUSTOM) {
            const schema_custom *c = f->aux;
            if (!c->item_table) continue;
            void *item = NULL;
            if (c->item_default && c->item_size) {
                item = calloc(1, c->item_size);
                if (item) c->item_default(item);
            }
            char sub[IO_PATH_MAX];
            snprintf(sub, sizeof sub, "%.*s%s", (int)(sizeof sub - 3), key, c->list ? "[]" : "");
            reference_rows(out, sub, c->item_table, item);
            free(item);
        }
    }
}

void io_write_reference(FILE *out)
{
    cdpr_scenario sc;
    memset(&sc, 0, sizeof sc);
    for (int s = 0; schema_sections[s]; ++s)
        if (schema_sections[s]->defaults) schema_sections[s]->defaults(&sc);
    for (int s = 0; schema_sections[s]; ++s) {
        const schema_section *sec = schema_sections[s];
        fprintf(out, "### `%s`%s\n\n%s\n\n", sec->name, sec->required ? " (required)" : "", sec->doc);
        fprintf(out, "| key | type | unit | default | meaning |\n|---|---|---|---|---|\n");
        reference_rows(out, sec->name, sec->table, (const char *)&sc + sec->offset);
        fputc('\n', out);
    }
}
