//! A time-series table with named columns: what a storage file (.mot/.sto) holds once read.
//!
//! `time` is its own vector (strictly increasing, finite, in s); the data columns are stored
//! column-major, so `column(name)` is a slice. The metadata a storage file carries travels with
//! the table: its name (the header's first line), `in_degrees`, the other `key=value` header
//! entries in file order, and the header's free-text lines.
//!
//! Units: a table holds what its file held. Which columns are rotational is the caller's
//! knowledge (a model's coordinates), so `degrees_to_radians` converts the columns it is given
//! and leaves `in_degrees` alone; call `set_in_degrees(false)` once every rotational column is
//! converted.

pub use crate::error::TableError;

/// A time series: `nrows` times, `ncols` named data columns (the time column is not one of them).
/// Two tables are equal when their contents and metadata are; where they were read from
/// ([`source`](Self::source)) does not count.
#[derive(Clone, Debug)]
pub struct Table {
    name: String,
    time: Vec<f64>,
    labels: Vec<String>,
    /// Column-major: column `j` is `data[j * nrows..(j + 1) * nrows]`.
    data: Vec<f64>,
    in_degrees: bool,
    header: Vec<(String, String)>,
    description: Vec<String>,
    /// The file the table was read from, for error messages.
    source: Option<String>,
}

impl PartialEq for Table {
    fn eq(&self, other: &Table) -> bool {
        self.name == other.name
            && self.time == other.time
            && self.labels == other.labels
            && self.data == other.data
            && self.in_degrees == other.in_degrees
            && self.header == other.header
            && self.description == other.description
    }
}

/// End conditions of an interpolating cubic spline.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum SplineEnd {
    /// Zero second derivative at both ends. Reproduces straight lines exactly, not cubics.
    Natural,
    /// Continuous third derivative at the second and the second-to-last knot (MATLAB's
    /// `spline`). Reproduces any cubic exactly; with 3 samples it is the parabola through them.
    NotAKnot,
}

type Result<T> = std::result::Result<T, TableError>;

impl Table {
    /// A table from its time vector and data columns (one `Vec` per label, each as long as
    /// `time`). Checks lengths, that times are finite and strictly increasing, and that labels
    /// are unique, non-empty, free of whitespace and not `time`. `in_degrees` starts false.
    pub fn new(name: impl Into<String>, time: Vec<f64>, labels: Vec<String>, columns: Vec<Vec<f64>>) -> Result<Table> {
        if columns.len() != labels.len() {
            return Err(TableError::LengthMismatch {
                what: "the list of columns".into(),
                expected: labels.len(),
                found: columns.len(),
            });
        }
        let n = time.len();
        let mut data = Vec::with_capacity(n * labels.len());
        for (label, c) in labels.iter().zip(&columns) {
            if c.len() != n {
                return Err(TableError::LengthMismatch {
                    what: format!("column '{label}'"),
                    expected: n,
                    found: c.len(),
                });
            }
            data.extend_from_slice(c);
        }
        Self::from_column_major(name, time, labels, data)
    }

    /// As [`new`](Self::new), with the columns already concatenated column-major
    /// (`data.len() == time.len() * labels.len()`).
    pub fn from_column_major(
        name: impl Into<String>,
        time: Vec<f64>,
        labels: Vec<String>,
        data: Vec<f64>,
    ) -> Result<Table> {
        let name = name.into();
        check_name(&name)?;
        check_time(&time)?;
        check_labels(&labels)?;
        if data.len() != time.len() * labels.len() {
            return Err(TableError::LengthMismatch {
                what: "the column-major data".into(),
                expected: time.len() * labels.len(),
                found: data.len(),
            });
        }
        Ok(Table { name, time, labels, data, in_degrees: false, header: Vec::new(), description: Vec::new(), source: None })
    }

    // --- shape and access --------------------------------------------------------------------

    /// Number of rows (time samples).
    pub fn nrows(&self) -> usize {
        self.time.len()
    }

    /// Number of data columns (time excluded).
    pub fn ncols(&self) -> usize {
        self.labels.len()
    }

    /// The times, s, strictly increasing.
    pub fn time(&self) -> &[f64] {
        &self.time
    }

    /// `(first, last)` time, or `None` for an empty table.
    pub fn time_range(&self) -> Option<(f64, f64)> {
        Some((*self.time.first()?, *self.time.last()?))
    }

    /// The data-column labels, in order (without `time`).
    pub fn labels(&self) -> &[String] {
        &self.labels
    }

    /// The index of the column labelled `name` (exact match).
    pub fn column_index(&self, name: &str) -> Result<usize> {
        self.labels.iter().position(|l| l == name).ok_or_else(|| self.unknown_column(name))
    }

    /// Whether a column is labelled `name`.
    pub fn has_column(&self, name: &str) -> bool {
        self.labels.iter().any(|l| l == name)
    }

    /// The column labelled `name`.
    pub fn column(&self, name: &str) -> Result<&[f64]> {
        let j = self.column_index(name)?;
        Ok(self.col(j))
    }

    /// Column `j` (0-based, time excluded).
    pub fn column_at(&self, j: usize) -> Result<&[f64]> {
        if j >= self.ncols() {
            return Err(TableError::ColumnOutOfRange { col: j, ncols: self.ncols() });
        }
        Ok(self.col(j))
    }

    /// The mutable column labelled `name`.
    pub fn column_mut(&mut self, name: &str) -> Result<&mut [f64]> {
        let j = self.column_index(name)?;
        let n = self.nrows();
        Ok(&mut self.data[j * n..(j + 1) * n])
    }

    /// The value at `row` of data column `col`.
    pub fn value(&self, row: usize, col: usize) -> Result<f64> {
        if row >= self.nrows() {
            return Err(TableError::RowOutOfRange { row, nrows: self.nrows() });
        }
        Ok(self.column_at(col)?[row])
    }

    /// Row `row` of the data columns, in label order, written into `out` (length `ncols`).
    pub fn row_into(&self, row: usize, out: &mut [f64]) -> Result<()> {
        if row >= self.nrows() {
            return Err(TableError::RowOutOfRange { row, nrows: self.nrows() });
        }
        if out.len() != self.ncols() {
            return Err(TableError::LengthMismatch {
                what: "the row buffer".into(),
                expected: self.ncols(),
                found: out.len(),
            });
        }
        for (j, o) in out.iter_mut().enumerate() {
            *o = self.data[j * self.nrows() + row];
        }
        Ok(())
    }

    /// Row `row` of the data columns, in label order.
    pub fn row(&self, row: usize) -> Result<Vec<f64>> {
        let mut out = vec![0.0; self.ncols()];
        self.row_into(row, &mut out)?;
        Ok(out)
    }

    /// The column-major data: column `j` is `[j * nrows, (j + 1) * nrows)`.
    pub fn data(&self) -> &[f64] {
        &self.data
    }

    fn col(&self, j: usize) -> &[f64] {
        let n = self.nrows();
        &self.data[j * n..(j + 1) * n]
    }

    fn unknown_column(&self, name: &str) -> TableError {
        let close = close_labels(name, &self.labels);
        let (suggestions, close) =
            if close.is_empty() { (self.labels.iter().take(20).cloned().collect(), false) } else { (close, true) };
        TableError::UnknownColumn {
            table: self.name.clone(),
            name: name.into(),
            suggestions,
            close,
            ncols: self.ncols(),
        }
    }

    // --- metadata ----------------------------------------------------------------------------

    /// The table's name (a storage file's first header line).
    pub fn name(&self) -> &str {
        &self.name
    }

    /// Renames the table. The name must be one line without surrounding whitespace, and not
    /// read as a header entry (`nRows=…`, `endheader`) when written.
    pub fn set_name(&mut self, name: impl Into<String>) -> Result<()> {
        let name = name.into();
        check_name(&name)?;
        self.name = name;
        Ok(())
    }

    /// The file the table was read from ([`read_storage`](crate::storage::read_storage)), if it
    /// was; errors about its values name it.
    pub fn source(&self) -> Option<&str> {
        self.source.as_deref()
    }

    /// Sets (or, with `None`, forgets) the file the table counts as read from.
    pub fn set_source(&mut self, source: Option<String>) {
        self.source = source;
    }

    /// What errors about the table's values call it: its file, else its name, else `what`.
    pub fn shown_as(&self, what: &str) -> String {
        match (&self.source, self.name.is_empty()) {
            (Some(path), _) => path.clone(),
            (None, false) => self.name.clone(),
            (None, true) => what.to_string(),
        }
    }

    /// Whether the rotational columns are in degrees (the `inDegrees` header).
    pub fn in_degrees(&self) -> bool {
        self.in_degrees
    }

    /// Sets the `inDegrees` flag; the values are not touched.
    pub fn set_in_degrees(&mut self, in_degrees: bool) {
        self.in_degrees = in_degrees;
    }

    /// The header's other `key=value` entries, in file order (not `version`, `nRows`,
    /// `nColumns`, `inDegrees`, which a writer derives from the table).
    pub fn header(&self) -> &[(String, String)] {
        &self.header
    }

    /// The value of header entry `key`, if present.
    pub fn header_value(&self, key: &str) -> Option<&str> {
        self.header.iter().find(|(k, _)| k == key).map(|(_, v)| v.as_str())
    }

    /// Sets header entry `key` (replacing it in place if present, else appending it).
    pub fn set_header_value(&mut self, key: impl Into<String>, value: impl Into<String>) -> Result<()> {
        let (key, value) = (key.into(), value.into());
        crate::storage::check_header_key(&key)?;
        if value.contains(['\n', '\r']) {
            return Err(TableError::InvalidHeaderText { text: value, reason: "a header value is one line" });
        }
        let value = value.trim().to_string();
        match self.header.iter_mut().find(|(k, _)| *k == key) {
            Some(entry) => entry.1 = value,
            None => self.header.push((key, value)),
        }
        Ok(())
    }

    /// Removes header entry `key`; returns its value.
    pub fn remove_header_value(&mut self, key: &str) -> Option<String> {
        let i = self.header.iter().position(|(k, _)| k == key)?;
        Some(self.header.remove(i).1)
    }

    /// The header's free-text lines (blank lines dropped), in file order.
    pub fn description(&self) -> &[String] {
        &self.description
    }

    /// Replaces the free-text header lines. Each must be one non-blank line that a reader would
    /// not take for a header entry.
    pub fn set_description(&mut self, lines: Vec<String>) -> Result<()> {
        for l in &lines {
            crate::storage::check_description_line(l)?;
        }
        self.description = lines.into_iter().map(|l| l.trim().to_string()).collect();
        Ok(())
    }

    /// Sets the metadata without checks (the storage reader, whose lines were classified).
    pub(crate) fn set_metadata_unchecked(
        &mut self,
        in_degrees: bool,
        header: Vec<(String, String)>,
        description: Vec<String>,
    ) {
        self.in_degrees = in_degrees;
        self.header = header;
        self.description = description;
    }

    /// A table with these rows and columns and this table's metadata.
    fn derived(&self, time: Vec<f64>, labels: Vec<String>, data: Vec<f64>) -> Result<Table> {
        let mut t = Table::from_column_major(self.name.clone(), time, labels, data)?;
        t.in_degrees = self.in_degrees;
        t.header = self.header.clone();
        t.description = self.description.clone();
        t.source = self.source.clone();
        Ok(t)
    }

    // --- selecting ---------------------------------------------------------------------------

    /// The rows with `t0 <= time <= t1`. Errors when the interval is not within the table's
    /// time range or holds no row.
    pub fn slice_time(&self, t0: f64, t1: f64) -> Result<Table> {
        if !(t0.is_finite() && t1.is_finite() && t0 <= t1) {
            return Err(TableError::InvalidInterval { t0, t1 });
        }
        let (first, last) = self.time_range().ok_or(TableError::Empty)?;
        for t in [t0, t1] {
            if t < first || t > last {
                return Err(TableError::OutsideTimeRange { time: t, first, last });
            }
        }
        let i0 = self.time.partition_point(|&t| t < t0);
        let i1 = self.time.partition_point(|&t| t <= t1);
        if i0 >= i1 {
            return Err(TableError::EmptySlice { t0, t1 });
        }
        self.rows(i0, i1)
    }

    /// Rows `[start, end)`.
    pub fn rows(&self, start: usize, end: usize) -> Result<Table> {
        if start > end || end > self.nrows() {
            return Err(TableError::RowOutOfRange { row: end.max(start), nrows: self.nrows() });
        }
        let data = (0..self.ncols()).flat_map(|j| self.col(j)[start..end].iter().copied()).collect();
        self.derived(self.time[start..end].to_vec(), self.labels.clone(), data)
    }

    /// The columns `names`, in that order.
    pub fn select(&self, names: &[&str]) -> Result<Table> {
        let idx = names.iter().map(|n| self.column_index(n)).collect::<Result<Vec<_>>>()?;
        let labels = names.iter().map(|s| s.to_string()).collect();
        let data = idx.iter().flat_map(|&j| self.col(j).iter().copied()).collect();
        self.derived(self.time.clone(), labels, data)
    }

    /// Appends a column.
    pub fn push_column(&mut self, label: impl Into<String>, values: Vec<f64>) -> Result<()> {
        let label = label.into();
        if values.len() != self.nrows() {
            return Err(TableError::LengthMismatch {
                what: format!("column '{label}'"),
                expected: self.nrows(),
                found: values.len(),
            });
        }
        check_label(&label, self.ncols() + 1)?;
        if let Some(first) = self.labels.iter().position(|l| *l == label) {
            return Err(TableError::DuplicateLabel { label, first: first + 1, second: self.ncols() + 1 });
        }
        self.labels.push(label);
        self.data.extend(values);
        Ok(())
    }

    /// The table with a column appended (builder form of [`push_column`](Self::push_column)).
    pub fn with_column(mut self, label: impl Into<String>, values: Vec<f64>) -> Result<Table> {
        self.push_column(label, values)?;
        Ok(self)
    }

    // --- units -------------------------------------------------------------------------------

    /// Multiplies the columns `names` by `factor`. All names are checked before any column
    /// changes.
    pub fn scale_columns(&mut self, names: &[&str], factor: f64) -> Result<()> {
        if !factor.is_finite() {
            return Err(TableError::NonFinite { what: "the scale factor".into(), value: factor });
        }
        let idx = names.iter().map(|n| self.column_index(n)).collect::<Result<Vec<_>>>()?;
        let n = self.nrows();
        for j in idx {
            self.data[j * n..(j + 1) * n].iter_mut().for_each(|x| *x *= factor);
        }
        Ok(())
    }

    /// Converts the columns `names` from degrees to radians. `in_degrees` is not changed.
    pub fn degrees_to_radians(&mut self, names: &[&str]) -> Result<()> {
        self.scale_columns(names, std::f64::consts::PI / 180.0)
    }

    /// Converts the columns `names` from radians to degrees. `in_degrees` is not changed.
    pub fn radians_to_degrees(&mut self, names: &[&str]) -> Result<()> {
        self.scale_columns(names, 180.0 / std::f64::consts::PI)
    }

    // --- resampling --------------------------------------------------------------------------

    /// The table at `times` (strictly increasing, within the time range), each column
    /// interpolated linearly. Sample times that hit a row return its values exactly.
    pub fn resample_linear(&self, times: &[f64]) -> Result<Table> {
        let loc = self.locate(times)?;
        let mut data = Vec::with_capacity(times.len() * self.ncols());
        for j in 0..self.ncols() {
            let y = self.col(j);
            data.extend(loc.iter().map(|l| match *l {
                Loc::Knot(i) => y[i],
                Loc::Between(i, b) => (1.0 - b) * y[i] + b * y[i + 1],
            }));
        }
        self.derived(times.to_vec(), self.labels.clone(), data)
    }

    /// The table at `times`, each column interpolated by a natural cubic spline through its
    /// samples (linear for 2 rows). See [`resample_spline`](Self::resample_spline).
    pub fn resample_cubic(&self, times: &[f64]) -> Result<Table> {
        self.resample_spline(times, SplineEnd::Natural)
    }

    /// The table at `times` (strictly increasing, within the time range), each column
    /// interpolated by a cubic spline with end conditions `end`. Sample times that hit a row
    /// return its values exactly.
    pub fn resample_spline(&self, times: &[f64], end: SplineEnd) -> Result<Table> {
        let loc = self.locate(times)?;
        let x = &self.time;
        let n = x.len();
        let h: Vec<f64> = x.windows(2).map(|w| w[1] - w[0]).collect();
        let solver = SplineSolver::new(&h, end);
        let mut m = vec![0.0; n];
        let mut data = Vec::with_capacity(times.len() * self.ncols());
        for j in 0..self.ncols() {
            let y = self.col(j);
            solver.second_derivatives(&h, y, &mut m);
            data.extend(loc.iter().map(|l| match *l {
                Loc::Knot(i) => y[i],
                Loc::Between(i, b) => {
                    let a = 1.0 - b;
                    a * y[i] + b * y[i + 1] + ((a * a * a - a) * m[i] + (b * b * b - b) * m[i + 1]) * h[i] * h[i] / 6.0
                }
            }));
        }
        self.derived(times.to_vec(), self.labels.clone(), data)
    }

    /// Where each of `times` falls: on a row, or between rows `i` and `i + 1` at fraction `b`.
    fn locate(&self, times: &[f64]) -> Result<Vec<Loc>> {
        check_time(times)?;
        let (first, last) = self.time_range().ok_or(TableError::Empty)?;
        times
            .iter()
            .map(|&t| {
                if t < first || t > last {
                    return Err(TableError::OutsideTimeRange { time: t, first, last });
                }
                let i = self.time.partition_point(|&x| x < t);
                Ok(if self.time[i] == t {
                    Loc::Knot(i)
                } else {
                    let (x0, x1) = (self.time[i - 1], self.time[i]);
                    Loc::Between(i - 1, (t - x0) / (x1 - x0))
                })
            })
            .collect()
    }
}

#[derive(Clone, Copy)]
enum Loc {
    Knot(usize),
    Between(usize, f64),
}

/// The factored tridiagonal system for a spline's second derivatives `M` at the knots; it
/// depends only on the knot spacing `h`, so one factorisation serves every column.
struct SplineSolver {
    end: SplineEnd,
    /// Unknowns solved by the tridiagonal system: `M[first..first + len]`.
    first: usize,
    /// Sub-diagonal, modified diagonal (after forward elimination) and super-diagonal.
    sub: Vec<f64>,
    diag: Vec<f64>,
    sup: Vec<f64>,
}

impl SplineSolver {
    fn new(h: &[f64], end: SplineEnd) -> SplineSolver {
        let n = h.len() + 1;
        let mut s = SplineSolver { end, first: 1, sub: vec![], diag: vec![], sup: vec![] };
        // Fewer than 3 knots: a line (M = 0). Not-a-knot with 3 knots: a parabola (handled in
        // `second_derivatives`).
        if n < 3 || (end == SplineEnd::NotAKnot && n == 3) {
            return s;
        }
        // Interior equations i = 1..n-2:
        //   h[i-1] M[i-1] + 2 (h[i-1] + h[i]) M[i] + h[i] M[i+1] = 6 (d[i] - d[i-1]).
        let k = n - 2;
        let (mut sub, mut diag, mut sup) = (vec![0.0; k], vec![0.0; k], vec![0.0; k]);
        for r in 0..k {
            let i = r + 1;
            sub[r] = h[i - 1];
            diag[r] = 2.0 * (h[i - 1] + h[i]);
            sup[r] = h[i];
        }
        if end == SplineEnd::NotAKnot {
            // M[0] = ((h0 + h1) M[1] - h0 M[2]) / h1, substituted into the first equation;
            // the mirror image at the last one.
            let (h0, h1) = (h[0], h[1]);
            diag[0] = (h0 + h1) * (h0 + 2.0 * h1) / h1;
            sup[0] = (h1 * h1 - h0 * h0) / h1;
            let (a, b) = (h[n - 3], h[n - 2]);
            diag[k - 1] = (a + b) * (2.0 * a + b) / a;
            // k >= 2 here (n = 3 returned above), so the two rows are distinct.
            sub[k - 1] = (a * a - b * b) / a;
        }
        // Forward elimination (Thomas); the systems are diagonally dominant.
        for r in 1..k {
            let w = sub[r] / diag[r - 1];
            diag[r] -= w * sup[r - 1];
            sub[r] = w;
        }
        s.sub = sub;
        s.diag = diag;
        s.sup = sup;
        s
    }

    /// The second derivatives `m` (length n) of the spline through `y`.
    fn second_derivatives(&self, h: &[f64], y: &[f64], m: &mut [f64]) {
        let n = y.len();
        m.iter_mut().for_each(|v| *v = 0.0);
        if n < 3 {
            return;
        }
        let d = |i: usize| (y[i + 1] - y[i]) / h[i];
        if self.end == SplineEnd::NotAKnot && n == 3 {
            let c = 2.0 * (d(1) - d(0)) / (h[0] + h[1]);
            m.iter_mut().for_each(|v| *v = c);
            return;
        }
        let k = n - 2;
        // Right-hand side, then forward substitution and back substitution.
        let mut r: Vec<f64> = (0..k).map(|r| 6.0 * (d(r + 1) - d(r))).collect();
        for i in 1..k {
            r[i] -= self.sub[i] * r[i - 1];
        }
        r[k - 1] /= self.diag[k - 1];
        for i in (0..k - 1).rev() {
            r[i] = (r[i] - self.sup[i] * r[i + 1]) / self.diag[i];
        }
        m[self.first..self.first + k].copy_from_slice(&r);
        if self.end == SplineEnd::NotAKnot {
            let (h0, h1) = (h[0], h[1]);
            m[0] = ((h0 + h1) * m[1] - h0 * m[2]) / h1;
            let (a, b) = (h[n - 3], h[n - 2]);
            m[n - 1] = ((a + b) * m[n - 2] - b * m[n - 3]) / a;
        }
    }
}

fn check_time(time: &[f64]) -> Result<()> {
    for (row, &t) in time.iter().enumerate() {
        if !t.is_finite() {
            return Err(TableError::NonFiniteTime { row, value: t });
        }
        if row > 0 && t <= time[row - 1] {
            return Err(TableError::TimeNotIncreasing { row, previous: time[row - 1], time: t });
        }
    }
    Ok(())
}

/// `index`: the column number from 1 (for the message).
fn check_label(label: &str, index: usize) -> Result<()> {
    let reason = if label.is_empty() {
        "a label cannot be empty"
    } else if label.chars().any(char::is_whitespace) {
        "a label cannot contain whitespace (storage files separate labels by it)"
    } else if label.eq_ignore_ascii_case("time") {
        "'time' is the time column, not a data column"
    } else {
        return Ok(());
    };
    Err(TableError::InvalidLabel { label: label.into(), index, reason })
}

fn check_labels(labels: &[String]) -> Result<()> {
    let mut seen = std::collections::HashMap::with_capacity(labels.len());
    for (i, l) in labels.iter().enumerate() {
        check_label(l, i + 1)?;
        if let Some(first) = seen.insert(l.as_str(), i) {
            return Err(TableError::DuplicateLabel { label: l.clone(), first: first + 1, second: i + 1 });
        }
    }
    Ok(())
}

fn check_name(name: &str) -> Result<()> {
    if name.contains(['\n', '\r']) {
        return Err(TableError::InvalidHeaderText { text: name.into(), reason: "a table name is one line" });
    }
    if name.trim() != name {
        return Err(TableError::InvalidHeaderText {
            text: name.into(),
            reason: "a table name has no surrounding whitespace",
        });
    }
    if !name.is_empty() && crate::storage::is_reserved_line(name) {
        return Err(TableError::InvalidHeaderText {
            text: name.into(),
            reason:
                "a reader would take this name for a header entry (version, nRows, nColumns, inDegrees, endheader, …)",
        });
    }
    Ok(())
}

/// Labels close to `name`: equal ignoring case, containing it or contained in it (ignoring
/// case), or within a small edit distance; best first, at most 5.
fn close_labels(name: &str, labels: &[String]) -> Vec<String> {
    let lower = name.to_lowercase();
    let max_dist = (name.chars().count() / 4).max(2);
    let mut scored: Vec<(usize, &String)> = labels
        .iter()
        .filter_map(|l| {
            let ll = l.to_lowercase();
            let score = if ll == lower {
                0
            } else if ll.contains(&lower) || lower.contains(&ll) {
                1
            } else {
                let d = edit_distance(&lower, &ll);
                if d > max_dist {
                    return None;
                }
                1 + d
            };
            Some((score, l))
        })
        .collect();
    scored.sort_by_key(|(s, _)| *s);
    scored.into_iter().take(5).map(|(_, l)| l.clone()).collect()
}

/// Levenshtein distance over chars.
fn edit_distance(a: &str, b: &str) -> usize {
    let b: Vec<char> = b.chars().collect();
    let mut prev: Vec<usize> = (0..=b.len()).collect();
    let mut cur = vec![0; b.len() + 1];
    for (i, ca) in a.chars().enumerate() {
        cur[0] = i + 1;
        for (j, &cb) in b.iter().enumerate() {
            cur[j + 1] = (prev[j] + usize::from(ca != cb)).min(prev[j + 1] + 1).min(cur[j] + 1);
        }
        std::mem::swap(&mut prev, &mut cur);
    }
    prev[b.len()]
}
