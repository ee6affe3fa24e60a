//! Recording signals: the in-memory log, the streamed CSV and its row
//! writer.

pub(crate) mod log;
pub(crate) mod row_writer;
pub(crate) mod stream;
