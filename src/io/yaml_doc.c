/* yaml_doc.c — a YAML document as a public read-only tree (cdpr_yaml_read), for files other than
 * scenarios: the same parser and the same refusals as the scenario loader (yaml_tree.c). */
#include <stdlib.h>
#include <string.h>

#include "cdpr/scenario.h"
#include "io/io_diag.h"
#include "io/yaml_tree.h"

/* Copies the private node n into the public node out; returns -1 on allocation failure. */
static int convert(const ynode *n, cdpr_yaml_node *out)
{
    memset(out, 0, sizeof *out);
    out->line = n->line;
    out->col = n->col;
    out->plain = n->plain;
    if (n->kind == YNODE_SCALAR) {
        char *t = malloc(n->len + 1);
        if (!t) return -1;
        memcpy(t, n->text, n->len);
        t[n->len] = '\0';
        out->kind = CDPR_YAML_SCALAR;
        out->text = t;
        return 0;
    }
    out->kind = n->kind == YNODE_MAP ? CDPR_YAML_MAP : CDPR_YAML_LIST;
    if (n->n == 0) return 0;
    cdpr_yaml_node *vals = calloc((size_t)n->n, sizeof *vals);
    cdpr_yaml_node *keys = n->kind == YNODE_MAP ? calloc((size_t)n->n, sizeof *keys) : NULL;
    out->vals = vals;
    out->keys = keys;
    if (!vals || (n->kind == YNODE_MAP && !keys)) return -1;
    for (int i = 0; i < n->n; ++i) {
        out->n = i + 1; /* what is filled so far, for cdpr_yaml_free after a failure */
        if ((keys && convert(n->keys[i], &keys[i]) != 0) || convert(n->vals[i], &vals[i]) != 0) return -1;
    }
    return 0;
}

static void free_inside(cdpr_yaml_node *n)
{
    free((char *)n->text);
    for (int i = 0; i < n->n; ++i) {
        if (n->keys) free_inside((cdpr_yaml_node *)&n->keys[i]);
        if (n->vals) free_inside((cdpr_yaml_node *)&n->vals[i]);
    }
    free((void *)n->keys);
    free((void *)n->vals);
}

void cdpr_yaml_free(cdpr_yaml_node *root)
{
    if (!root) return;
    free_inside(root);
    free(root);
}

cdpr_status cdpr_yaml_read(const char *name, const char *text, size_t length, cdpr_yaml_node **root,
                           cdpr_diag_fn diag, void *user)
{
    *root = NULL;
    io_diags d;
    memset(&d, 0, sizeof d);
    ytree_place place = {IO_ORIGIN_FILE, 0, 0};
    ynode *tree = NULL;
    int rc = ytree_parse(text, length, &place, &d, &tree);
    cdpr_status st = rc != 0 || d.n > 0 ? CDPR_ERR_INPUT : CDPR_OK;
    if (d.nomem) st = CDPR_ERR_NOMEM;
    if (st == CDPR_OK && tree && !ynode_is_null(tree)) {
        cdpr_yaml_node *out = calloc(1, sizeof *out);
        if (!out || convert(tree, out) != 0) {
            cdpr_yaml_free(out);
            st = CDPR_ERR_NOMEM;
        } else {
            *root = out;
        }
    }
    ynode_free(tree);
    io_diag_emit(&d, name, diag, user);
    io_diag_free(&d);
    return st;
}
