# cython: language_level=3, embedsignature=True
# distutils: language=c++
# distutils: define_macros=NPY_NO_DEPRECATED_API=NPY_1_7_API_VERSION
"""PySPH's linked-list neighbour search, with two shortcuts for 2-D scenes
of many particle arrays (compiled by :mod:`sphreaer_pysph.nnps`).

``LinkedListNNPS.find_nearest_neighbors`` (pysph/base/linked_list_nnps.pyx)
visits 27 cells around a particle in every dimension; in 2-D 18 of them
are rejected one by one. And the spillway scenes keep their inflow and
outlet buffers in arrays of their own, so every fluid particle queries
arrays that lie metres away from it. This class

* visits only the 9 cells of the particle's layer when the grid has one
  layer of cells in z (2-D), in the order PySPH visits them, and
* returns at once when the source array has no particle in the 3 x 3
  cells around the destination particle (the cells' range of each array
  is found when the particles are binned, from the same arithmetic).

Neither changes which neighbours are found, nor their order: the
neighbour lists, and so the results, are PySPH's to the bit
(tests/test_nnps.py).
"""
from pysph.base.nnps_base cimport (
    NNPSParticleArrayWrapper, find_cell_id_raw, get_valid_cell_index, norm2,
    UINT_MAX
)
from pysph.base.linked_list_nnps cimport LinkedListNNPS
from cyarray.carray cimport UIntArray, IntArray

cdef extern from 'limits.h':
    cdef int INT_MAX
    cdef int INT_MIN


cdef class LinkedListNNPS2D(LinkedListNNPS):
    """``LinkedListNNPS`` with the shortcuts of the module docstring; the
    same constructor."""
    # per array: the least and greatest cell index in x and in y of its
    # particles when they were binned (empty array: least > greatest)
    cdef IntArray cell_ranges
    cdef int src_lo_x, src_hi_x, src_lo_y, src_hi_y
    # one layer of cells in z (set at binning): the 2-D path applies
    cdef bint one_layer

    def __cinit__(self, *args, **kw):
        # LinkedListNNPS.__init__ already calls update(), which fills this
        # array: __cinit__ is the only hook that runs before it
        self.cell_ranges = IntArray(0)

    cpdef update(self):
        LinkedListNNPS.update(self)
        self.one_layer = self.ncells_per_dim.data[2] == 1
        self._find_cell_ranges()

    cdef _find_cell_ranges(self):
        cdef int i, cx, cy, cz
        cdef long j, n
        cdef int lo_x, hi_x, lo_y, hi_y
        cdef NNPSParticleArrayWrapper pa
        cdef double* xmin = self.xmin.data
        cdef double cell_size = self.cell_size
        cdef double* x
        cdef double* y
        cdef double* z
        self.cell_ranges.resize(4*self.narrays)
        for i in range(self.narrays):
            pa = self.pa_wrappers[i]
            n = pa.get_number_of_particles()
            x, y, z = pa.x.data, pa.y.data, pa.z.data
            lo_x = lo_y = INT_MAX
            hi_x = hi_y = INT_MIN
            for j in range(n):
                # as LinkedListNNPS._bin finds the cell of a particle
                find_cell_id_raw(x[j] - xmin[0], y[j] - xmin[1],
                                 z[j] - xmin[2], cell_size, &cx, &cy, &cz)
                lo_x = min(lo_x, cx)
                hi_x = max(hi_x, cx)
                lo_y = min(lo_y, cy)
                hi_y = max(hi_y, cy)
            self.cell_ranges.data[4*i] = lo_x
            self.cell_ranges.data[4*i + 1] = hi_x
            self.cell_ranges.data[4*i + 2] = lo_y
            self.cell_ranges.data[4*i + 3] = hi_y

    cpdef set_context(self, int src_index, int dst_index):
        LinkedListNNPS.set_context(self, src_index, dst_index)
        cdef int* r = self.cell_ranges.data + 4*src_index
        self.src_lo_x, self.src_hi_x = r[0], r[1]
        self.src_lo_y, self.src_hi_y = r[2], r[3]

    cdef void find_nearest_neighbors(self, size_t d_idx,
                                     UIntArray nbrs) noexcept nogil:
        if not self.one_layer:
            LinkedListNNPS.find_nearest_neighbors(self, d_idx, nbrs)
            return

        cdef int* ncells_per_dim = self.ncells_per_dim.data

        cdef int n_cells = self.n_cells
        cdef int dim = self.dim
        cdef double* s_x = self.src.x.data
        cdef double* s_y = self.src.y.data
        cdef double* s_z = self.src.z.data
        cdef double* s_h = self.src.h.data
        cdef unsigned int* s_gid = self.src.gid.data
        cdef double x = self.dst.x.data[d_idx]
        cdef double y = self.dst.y.data[d_idx]
        cdef double z = self.dst.z.data[d_idx]
        cdef unsigned int* head = self.head.data
        cdef unsigned int* next = self.next.data
        cdef double* xmin = self.xmin.data
        cdef double radius_scale = self.radius_scale
        cdef double hi2, hj2, xij2
        cdef unsigned int _next
        cdef int cid_x, cid_y, cid_z, ix, iy
        cdef long cell_index, orig_length

        find_cell_id_raw(x - xmin[0], y - xmin[1], z - xmin[2],
                         self.cell_size, &cid_x, &cid_y, &cid_z)
        # PySPH's loop finds a source particle only in the 3 x 3 cells
        # around (cid_x, cid_y), and only in the layer cid_z + shift = 0
        if (cid_x + 1 < self.src_lo_x or cid_x - 1 > self.src_hi_x or
                cid_y + 1 < self.src_lo_y or cid_y - 1 > self.src_hi_y or
                cid_z < -1 or cid_z > 1):
            return

        hi2 = radius_scale*self.dst.h.data[d_idx]
        hi2 *= hi2
        orig_length = nbrs.length
        for ix in range(cid_x - 1, cid_x + 2):
            for iy in range(cid_y - 1, cid_y + 2):
                cell_index = get_valid_cell_index(ix, iy, 0, ncells_per_dim,
                                                  dim, n_cells)
                if cell_index > -1:
                    _next = head[cell_index]
                    while _next != UINT_MAX:
                        hj2 = radius_scale*s_h[_next]
                        hj2 *= hj2
                        xij2 = norm2(s_x[_next] - x, s_y[_next] - y,
                                     s_z[_next] - z)
                        if xij2 < hi2 or xij2 < hj2:
                            nbrs.c_append(_next)
                        _next = next[_next]
        if self.sort_gids:
            self._sort_neighbors(&nbrs.data[orig_length],
                                 nbrs.length - orig_length, s_gid)
