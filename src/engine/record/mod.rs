//! Recording signals: the in-memory log (every cycle, or one in N), the
//! streamed CSV and its row writer.

pub(crate) mod every;
pub(crate) mod log;
pub(crate) mod row_writer;
pub(crate) mod stream;
