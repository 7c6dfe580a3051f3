# Tests of dem/shape (surface meshes, sphere filling, generated aggregates, gradings).
